import servovalve;

/// Fig. 7: jump response at U = 8 V, a family of curves over the supply pressure.
component Fig7 {
    param Uamp = 8 [V]        "amplitude of the input voltage";
    param tstep1 = 0.01 [s]   "rise time";
    param tjum = 0.02 [s]     "time at the amplitude";
    param tstep2 = 0.01 [s]   "fall time";
    param p1 = 2.1e7 [Pa]     "supply pressure";
    Servovalve sv(p1 = p1, p10 = 1.5e6);
    sv.U = Uamp*trapezoid(time, 0, tstep1, tjum, tstep2);

    simulate {
        stop = 0.08;
        output = 1e-4;
        record = (sv.U, sv.h, sv.z);
        sweep p1 = [7e6, 21e6];
    }
}
