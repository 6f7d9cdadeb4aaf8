// Exponential decay: der(x) = -x/tau, x(0) = x0. The exact solution is x0*exp(-t/tau).
component Decay {
    param tau = 0.5 [s] "time constant";
    param x0 = 2 "initial value";
    var x "the decaying quantity";
    init x = x0;
    der(x) = -x/tau;

    simulate {
        stop = 2;
        output = 0.01;
        record = (x, der(x));
        sweep tau = [0.5, 1];
    }
}
