/// A crossing of a loop block's tear while the states rest: IDAS's interpolated tears lag
/// where its steps are long (nothing moves its states), and the native loop located the
/// crossing 4 ms late; the tears at the samples are now solved anew.
component TearCrossingAtRest {
    var x, z;
    discrete Boolean on;
    init x = 0;
    der(x) = (if on then 1 else 0);
    z + 0.1*sin(z) = 25*sin(2*pi*0.25*time);
    on = z > 15;
    simulate { stop = 1; output = 0.001; rtol = 1e-6; record = (x, z, on); }
}
