import blocks;

/// The continuous blocks against their closed forms (tests/test_library_blocks.py): a limited
/// integrator driven into both limits, an approximate derivative of a ramp, the step response of
/// a second-order block, a two-input three-output state space system, the analytic derivative of
/// a sine; the MSL's parameter and variable names of Sum and LimPID with their old aliases.
component Continuous {
    blocks.LimIntegrator lim(k = 2, outMax = 1, outMin = -0.5);
    blocks.Derivative deriv(k = 2, T = 0.05);
    blocks.SecondOrder second(k = 1.5, w = 10, D = 0.3);
    blocks.StateSpace ss(nx = 2, nin = 2, nout = 3, A = [0, 1, -4, -0.4], B = [0, 0, 1, 2],
                         C = [1, 0, 0, 1, 1, 1], D = [0, 0, 0, 0, 0.5, 0], x_start = [0.2, 0]);
    blocks.Der d;
    param w = 3 [rad/s] "frequency of the sine differentiated";
    blocks.Sum sumNew(nin = 3, k = [1, 2, 3]);
    blocks.Sum sumOld(n = 3, k = [1, 2, 3]);
    blocks.LimPID pid(k = 5, Ti = 0.2, Td = 0.05, yMax = 2);
    blocks.FirstOrder plant(k = 1, T = 0.5);
    lim.u = if time < 1 then 1 else -1;
    deriv.u = 3*time;
    second.u = 1;
    ss.u[1] = 1;
    ss.u[2] = -0.5;
    d.u = sin(w*time);
    for i in 1:3 { sumNew.u[i] = i*time; sumOld.u[i] = i*time; }
    pid.u_s = 1.5*step(time, 0.1);
    pid.u_m = plant.y;
    plant.u = pid.y;
    simulate {
        stop = 2.5; output = 0.001; rtol = 1e-8; atol = 1e-10;
        record = (lim.y, deriv.y, second.y, ss.y, ss.x, d.y, sumNew.y, sumOld.y,
                  pid.controlError, pid.err, pid.u_s, pid.u_m);
    }
}
