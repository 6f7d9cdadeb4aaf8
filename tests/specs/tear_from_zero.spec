/// A loop block whose iteration variable has no `init`: its Newton iteration starts at 0,
/// where `1/y` cannot be evaluated.
component TearFromZero {
    var x, y;
    der(x) = -x + y;
    y*y*y + y = 2 + 1/y;
    init x = 1;
    simulate { stop = 1; }
}
