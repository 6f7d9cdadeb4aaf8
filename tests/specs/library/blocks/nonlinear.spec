import blocks;

/// The nonlinear blocks (tests/test_library_blocks.py): a sine between moving limits, through
/// dead zones, and steps through slew rate limiters.
component Nonlinear {
    param f = 1 [Hz] "the frequency of the sine";
    var s "a sine";
    s = sin(2*pi*f*time);
    blocks.VariableLimiter limiter;
    blocks.VariableLimiter strictLimiter(strict = true);
    blocks.DeadZone dead(uMax = 0.4);
    blocks.DeadZone deadAsym(uMax = 0.6, uMin = -0.2);
    blocks.SlewRateLimiter slew(Rising = 2);
    blocks.SlewRateLimiter slewFrom(Rising = 3, Falling = -1, initType = 4, y_start = -1,
                                    Td = 1e-4);
    limiter.u = s;
    limiter.limit1 = 0.5 + 0.2*time;
    limiter.limit2 = -0.3;
    strictLimiter.u = s;
    strictLimiter.limit1 = 0.5 + 0.2*time;
    strictLimiter.limit2 = -0.3;
    dead.u = s;
    deadAsym.u = s;
    slew.u = 0.3 + step(time, 0.2) - 1.5*step(time, 1.2);
    slewFrom.u = slew.u;
    simulate {
        stop = 2.5; output = 0.001;
        record = (s, limiter.y, strictLimiter.y, dead.y, deadAsym.y, slew.u, slew.y, slewFrom.y);
    }
}
