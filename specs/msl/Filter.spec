import blocks;

/// Modelica.Blocks.Examples.Filter: the step response of third-order low-pass filters of four
/// kinds at a cut-off of 2 Hz, each started at rest on the step's offset.
component Filter {
    const order = 3;
    param f_cut = 2 [Hz] "cut-off frequency";
    blocks.Filter CriticalDamping(analogFilter = 1, order = order, f_cut = f_cut);
    blocks.Filter Bessel(analogFilter = 2, order = order, f_cut = f_cut);
    blocks.Filter Butterworth(analogFilter = 3, order = order, f_cut = f_cut);
    blocks.Filter ChebyshevI(analogFilter = 4, order = order, f_cut = f_cut);
    var u "the step";
    u = 0.1 + step(time, 0.1);
    CriticalDamping.u = u;
    Bessel.u = u;
    Butterworth.u = u;
    ChebyshevI.u = u;
    simulate {
        start = 0;
        stop = 0.9;
        output = 0.00018;
        rtol = 1e-6;
        record = (Bessel.x, Butterworth.x, ChebyshevI.x, CriticalDamping.x);
    }
}
