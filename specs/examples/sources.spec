/// The time sources and tables: a pulse train, a sawtooth, a periodic trapezoid, a curve through
/// points and a table read from `profile.csv`, each driving a first-order lag.
component Sources {
    param T = 0.05 [s] "time constant of the lags";
    param xs[4] = [0, 0.5, 1.5, 2] [s];
    var u[5], y[5];
    u[1] = pulse(time, 0.1, 0.4, 0.2);                  // 1 for 0.1 s every 0.4 s from 0.2 s
    u[2] = sawtooth(time, 0.5, 0);                      // 0 up to 1 every 0.5 s
    u[3] = trapezoid(time, 0.1, 0.1, 0.2, 0.1, 1);      // repeated every second
    u[4] = interp(time, xs, [0, 1, 1, 0]);              // through the points, flat outside
    u[5] = table(time, "profile.csv", "force")/100;     // linear between rows, a jump at 1 s
    for k in 1:5 { T*der(y[k]) = u[k] - y[k]; }
    simulate {
        stop = 2.5;
        output = 0.01;
        record = (u, y);
    }
}
