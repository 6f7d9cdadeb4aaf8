import blocks;

/// The logical blocks (tests/test_library_blocks.py): a hysteresis on a sine that starts a
/// timer, comparisons that drive a switch and gates, and the truth table of two set-reset
/// flip-flops, their inputs windows in time.
component Logical {
    param f = 1 [Hz] "the frequency of the sines";
    var s "a sine", c "a cosine";
    s = sin(2*pi*f*time);
    c = cos(2*pi*f*time);
    blocks.Hysteresis hyst(uLow = -0.3, uHigh = 0.5);
    blocks.Timer timer;
    blocks.GreaterThreshold gt(threshold = 0.2);
    blocks.LessThreshold lt(threshold = -0.1);
    blocks.Greater greater;
    blocks.Less less;
    blocks.And and1;
    blocks.Or or1;
    blocks.Not not1;
    blocks.Switch sw;
    blocks.Integrator area;
    blocks.RSFlipFlop ff;
    blocks.RSFlipFlop ffSet(Qini = true);
    hyst.u = s;
    timer.u = hyst.y;
    gt.u = s;
    lt.u = s;
    greater.u1 = s;
    greater.u2 = c;
    less.u1 = s;
    less.u2 = c;
    and1.u1 = gt.y;
    and1.u2 = greater.y;
    or1.u1 = lt.y;
    or1.u2 = less.y;
    not1.u = and1.y;
    sw.u1 = 1 + s;
    sw.u2 = gt.y;
    sw.u3 = -2;
    area.u = sw.y;
    ff.S = time >= 0.1 and time < 0.2 or time >= 0.5 and time < 0.7;
    ff.R = time >= 0.3 and time < 0.4 or time >= 0.5 and time < 0.6 or time >= 0.8 and time < 0.9;
    ffSet.S = false;
    ffSet.R = time >= 0.3 and time < 0.4;
    simulate {
        stop = 2; output = 0.001; rtol = 1e-8; atol = 1e-10; events = true;
        record = (s, c, hyst.y, timer.y, gt.y, lt.y, greater.y, less.y, and1.y, or1.y, not1.y,
                  sw.y, area.y, ff.S, ff.R, ff.Q, ff.QI, ffSet.Q, ffSet.QI);
    }
}
