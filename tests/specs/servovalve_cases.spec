// Scenarios of the servovalve for its tests: longer horizons, steady states, extra records.
import "../../specs/servovalve/fig4_step.spec";
import "../../specs/servovalve/fig6_jump.spec";

/// Fig. 4 long enough for the slow mode of the spool to settle.
component Settle extends Fig4 {
    simulate {
        stop = 0.3;
        output = 0.005;
        record = (sv.U, sv.I, sv.h, sv.z, sv.nf.qV1, sv.nf.qV8);
    }
}

/// The steady state after the ramp, solved directly (der = 0), then held for a moment.
component Steady extends Fig4 {
    simulate {
        start = 0.02;
        stop = 0.021;
        output = 0.001;
        init = steady;
        record = (sv.U, sv.I, sv.h, sv.z);
        sweep Uamp = [1, 2, -1];
    }
}

/// The first part of Fig. 4 (the ramp and its corner) with fixed-step RK4 at 5e-6 s.
component RampRK4 extends Fig4 {
    simulate {
        stop = 0.014;
        output = 1e-4;
        method = rk4;
        step = 5e-6;
        record = (sv.U, sv.h, sv.z);
        sweep Uamp = [2, 8];
    }
}

/// The same with the default implicit method.
component RampImplicit extends Fig4 {
    simulate {
        stop = 0.014;
        output = 1e-4;
        record = (sv.U, sv.h, sv.z);
        sweep Uamp = [2, 8];
    }
}

/// The same with the explicit adaptive method and no step limit: its trial steps of the stiff
/// torque motor go where the flapper would close a nozzle, and are rejected.
component RampRK45 extends Fig4 {
    simulate {
        stop = 0.014;
        output = 1e-4;
        method = rk45;
        record = (sv.U, sv.h, sv.z);
        sweep Uamp = [2, 8];
    }
}

/// At rest: no input at all.
component Rest extends Fig4 {
    param Uamp = 0 [V];
    simulate {
        stop = 0.02;
        output = 1e-3;
        record = (sv.U, sv.h, sv.z, sv.dp, sv.nf.qV1, sv.nf.qV8);
    }
}

/// The first 4 ms of Fig. 4 with fixed-step RK4 at 5e-6 s, beside the hand-written yardstick.
component ShortRK4 extends Fig4 {
    simulate {
        stop = 0.004;
        output = 1e-4;
        method = rk4;
        step = 5e-6;
        record = (sv.U, sv.h, sv.z);
        sweep Uamp = [2, 8];
    }
}
