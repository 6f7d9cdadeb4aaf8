import blocks;

/// FixedDelay of a sine, and a feedback loop through a delay (der(x) = -x(t - 1)).
component Delays {
    blocks.Sine sine(f = 0.5);
    blocks.FixedDelay late(delayTime = 0.25);
    blocks.FixedDelay loop(delayTime = 1);
    var x;
    init x = 1;
    late.u = sine.y;
    loop.u = x;
    der(x) = -loop.y;
    simulate { stop = 2; output = 0.05; record = (sine.y, late.y, x); }
}
