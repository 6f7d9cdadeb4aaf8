// Fig. 4 with each integration method, for benchmarks/bench_servovalve.py.
import "../../specs/servovalve/fig4_step.spec";

component Fig4Lsoda extends Fig4 {
    simulate { stop = 0.06; output = 1e-4; method = lsoda; 
               record = (sv.U, sv.h, sv.z); sweep Uamp = [2, 8]; }
}

component Fig4Bdf extends Fig4 {
    simulate { stop = 0.06; output = 1e-4; method = bdf; 
               record = (sv.U, sv.h, sv.z); sweep Uamp = [2, 8]; }
}

component Fig4Radau extends Fig4 {
    simulate { stop = 0.06; output = 1e-4; method = radau; 
               record = (sv.U, sv.h, sv.z); sweep Uamp = [2, 8]; }
}

component Fig4Rk45 extends Fig4 {
    simulate { stop = 0.06; output = 1e-4; method = rk45;
               record = (sv.U, sv.h, sv.z); sweep Uamp = [2, 8]; }
}

component Fig4Euler extends Fig4 {
    simulate { stop = 0.06; output = 1e-4; method = euler; step = 2e-6;
               record = (sv.U, sv.h, sv.z); sweep Uamp = [2, 8]; }
}

component Fig4Rk4 extends Fig4 {
    simulate { stop = 0.06; output = 1e-4; method = rk4; step = 5e-6;
               record = (sv.U, sv.h, sv.z); sweep Uamp = [2, 8]; }
}

/// A Monte-Carlo study of Fig. 4 at 8 V: the diameters of R2, R3 and the nozzles scattered
/// by 2 % (one standard deviation), `members` samples.
component Fig4MonteCarlo extends Fig4 {
    param Uamp = 8 [V];
    param members = 1000;
    simulate {
        stop = 0.06; output = 1e-3; record = (sv.h, sv.z); seed = 1;
        sweep sv.nf.dr2 = normal(0.22e-3, 0.02*0.22e-3, members);
        sweep sv.nf.dr3 = normal(0.22e-3, 0.02*0.22e-3, members);
        sweep sv.nf.N1.dnoz = normal(4e-4, 0.02*4e-4, members);
        sweep sv.nf.N2.dnoz = normal(4e-4, 0.02*4e-4, members);
    }
}
