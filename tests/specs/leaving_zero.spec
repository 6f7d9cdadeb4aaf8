/// A state held exactly at 0 until a time event, then moving: the strict relation `x > 0`
/// turns true where it leaves 0, on every backend (the native loop once took a crossing
/// function exactly 0 at a stretch's start for one already on the side it moves to).
component LeavingZero {
    var x;
    discrete Integer n;
    init x = 0;
    der(x) = (if time < 0.5 then 0 else 1);
    n = (if x > 0 then 1 else 0);
    simulate { stop = 1; output = 0.05; record = (x, n); }
}
