/// `elsewhen` picks the first branch that turns true; a list fires when any turns true;
/// `when initial()` fires once at the start; `change` and `edge` of a discrete equation.
component Branches {
    param Integer n0 = 2;
    discrete Integer which = 0, listed = 0, starts = 0, changes = 0, hits = 0;
    discrete Integer quotient, remainder;
    discrete Boolean up;
    var x;
    init x = 0;
    der(x) = 1;
    up = x > 0.5;
    quotient = div(listed + 7, n0);
    remainder = mod(listed - 7, n0 + 1);
    when x > 0.3 { which := 1; } elsewhen x > 0.2 { which := 2; } elsewhen x > 0.7 { which := 3; }
    when {x > 0.25, x > 0.45, sample(0.6, 1)} { listed := listed + 1; }
    when initial() { starts := starts + n0; }
    when change(up) { changes := changes + 1; }
    when edge(up) { hits := hits + 10; }
    simulate {
        stop = 1; output = 0.05;
        record = (which, listed, starts, up, changes, hits, quotient, remainder);
    }
}
