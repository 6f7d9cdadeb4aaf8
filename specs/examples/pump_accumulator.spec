// A pump charging an accumulator, parameterized from catalogue values (hydraulics' datasheet
// components): `polesynth run specs/examples/pump_accumulator.spec --display accumulator.p=bar`.
import hydraulics;
import rotational;

/// A 4 cm^3/rev pump turned at a constant 1450 rpm (5.5 l/min) charges a 1 l accumulator,
/// precharged to 50 bar, through a check valve; a relief valve at the pump guards the line at
/// 150 bar. Once the check valve cracks, the accumulator fills below its precharge at once,
/// then along its gas law `(p + p_atm)*V_gas^1.4 = const`, steeper as the gas shrinks, until
/// the relief valve cracks (after about 5.9 s) and takes the pump's whole flow: the
/// accumulator is left charged just below the relief pressure, the check valve shut behind it.
component PumpAccumulator {
    rotational.ConstantSpeed motor(w_fixed = 2*pi*1450/60);
    hydraulics.FixedDisplacementPump pump(D = 4e-6, eta_v = 0.95, eta_hm = 0.9);
    hydraulics.Tank tank;
    hydraulics.Volume line(V = 1e-4, B = 1.4e9);
    hydraulics.ReliefValve relief(p_crack = 1.5e7, dqdp = 1e-9);
    hydraulics.CheckValve check(p_crack = 5e4, dqdp = 1e-8);
    hydraulics.Accumulator accumulator(V0 = 1e-3, p0 = 5e6, n = 1.4);
    connect(motor.flange, pump.flange);
    connect(tank.port, pump.a, relief.T);
    connect(pump.b, line.port, relief.P, check.a);
    connect(check.b, accumulator.port);
    simulate {
        stop = 10;
        output = 0.01;
        rtol = 1e-7;    // the check valve closes onto the kink of its law: finer steps there
        record = (line.p, accumulator.p, accumulator.V, relief.q, check.q, pump.Q, pump.tau);
    }
}
