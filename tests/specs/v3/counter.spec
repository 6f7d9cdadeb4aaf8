/// An Integer counter of sample instants and of the crossings of a sine: exact whole numbers,
/// whatever the integrator; `integer()` floors a Real.
component Counter {
    param Boolean double = false;
    param w = 1 [rad/s];
    discrete Integer ticks = 0, crossings = 0, level;
    var y;
    init y = 0;
    der(y) = cos(w*time);
    level = integer(3.5*y);
    when sample(0, 0.1) { ticks := ticks + (if double then 2 else 1); }
    when y > 0.5 { crossings := crossings + 1; }
    simulate { stop = 13; output = 0.25; record = (y, ticks, crossings, level);
               sweep double = [false, true]; }
}
