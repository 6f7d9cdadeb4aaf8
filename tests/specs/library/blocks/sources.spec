import blocks;

/// The signal sources of blocks at chosen parameters, each against its formula
/// (tests/test_library_blocks.py); integrators of the step give the run states, one of them
/// a LimIntegrator with strict limits (no events: alone here, away from stiff blocks, since the
/// integrator must resolve its limit within its steps).
component Sources {
    blocks.Constant constant(k = 2.5);
    blocks.Step step(height = 2, offset = -1, startTime = 0.3);
    blocks.Ramp ramp(height = 3, duration = 0.4, offset = 1, startTime = 0.2);
    blocks.Sine sine(amplitude = 2, f = 1.5, phase = 0.3, offset = 0.5, startTime = 0.1);
    blocks.Sine sineC(f = 1, phase = 0.5, startTime = 0.25, continuous = true);
    blocks.Cosine cosine(amplitude = 1.5, f = 2, phase = -0.2, offset = 1, startTime = 0.2);
    blocks.ExpSine expSine(amplitude = 2, f = 3, phase = 0.1, damping = 1.5, startTime = 0.1);
    blocks.Pulse pulse(amplitude = 3, width = 40, period = 0.25, offset = 1, startTime = 0.1,
                       nperiod = 4);
    blocks.SawTooth saw(amplitude = 2, period = 0.3, offset = -1, startTime = 0.05);
    blocks.Trapezoid trap(amplitude = 2, rising = 0.1, width = 0.2, falling = 0.15, period = 0.6,
                          offset = 0.5, startTime = 0.1, nperiod = 2);
    blocks.TimeTable tt(nrow = 4, table = [0, 0, 0.5, 2, 0.5, 3, 1, 1], startTime = 0.2,
                        offset = 1);
    blocks.CombiTimeTable ct(nrow = 4, ncol = 3,
                             table = [0, 0, 1,  0.4, 2, 1,  0.4, 3, -1,  1.2, 1, 0],
                             offset = [0.5, 0], shiftTime = 0.1, timeScale = 0.5);
    blocks.CombiTimeTable hold(nrow = 3, table = [0.2, 1, 0.6, 3, 1, 2], extrapolation = 1);
    blocks.CombiTimeTable stairs(nrow = 3, table = [0.2, 1, 0.6, 3, 1, 2], smoothness = 3);
    blocks.Integrator integ;
    blocks.LimIntegrator limStrict(k = 2, outMax = 1, outMin = -0.5, strict = true);
    var tMin "ct's first time", tMax "its last";
    tMin = ct.t_min;
    tMax = ct.t_max;
    integ.u = step.y;
    limStrict.u = if time < 0.8 then 1 else -1;
    simulate {
        stop = 1.5; output = 0.001;
        record = (constant.y, step.y, ramp.y, sine.y, sineC.y, cosine.y, expSine.y, pulse.y, saw.y,
                  trap.y, tt.y, ct.y, hold.y, stairs.y, integ.y,
                  tMin, tMax, limStrict.y);
    }
}
