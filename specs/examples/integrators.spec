/// A chain of N integrators from a constant: x[k](t) = t^k/k!, the closed form the tests check.
component Integrators {
    const N = 6;
    var x[N];
    der(x[1]) = 1;
    for k in 2:N { der(x[k]) = x[k - 1]; }
    simulate { stop = 2; record = (x); }
}
