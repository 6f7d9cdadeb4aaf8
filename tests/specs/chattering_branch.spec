/// A branch that switches itself back: der(x) turns x round at 0, for ever (chattering).
component ChatteringBranch {
    var x;
    der(x) = if x > 0 then -1 else 1;
    init x = 0.5;
    simulate { stop = 1; maxevents = 200; }
}
