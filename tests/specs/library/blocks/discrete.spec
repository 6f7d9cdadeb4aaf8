import blocks;

/// The sampled blocks on a sine plus a ramp (tests/test_library_blocks.py): a sampler from
/// 0.25 s, a zero-order hold from the start, whose staircase an integrator integrates, and a
/// unit delay.
component Discrete {
    param f = 1 [Hz] "the frequency of the sine";
    param rate = 1 [1/s] "the slope of the ramp";
    var u "the input";
    u = sin(2*pi*f*time) + rate*time;
    blocks.Sampler sampler(samplePeriod = 0.1, startTime = 0.25);
    blocks.ZeroOrderHold hold(samplePeriod = 0.1);
    blocks.UnitDelay delay(samplePeriod = 0.1, y_start = -1);
    blocks.Integrator area;
    sampler.u = u;
    hold.u = u;
    delay.u = u;
    area.u = hold.y;
    simulate { stop = 1; output = 0.001; record = (u, sampler.y, hold.y, delay.y, area.y); }
}
