import servovalve;

/// Fig. 6: jump response. U rises to `Uamp` during `tstep1`, stays for `tjum`, and falls back to 0
/// during `tstep2`; a family of curves over the amplitude, at the supply pressure of 21 MPa.
component Fig6 {
    param Uamp = 2 [V]        "amplitude of the input voltage";
    param tstep1 = 0.01 [s]   "rise time";
    param tjum = 0.02 [s]     "time at the amplitude";
    param tstep2 = 0.01 [s]   "fall time";
    Servovalve sv(p1 = 2.1e7, p10 = 1.5e6);
    sv.U = Uamp*trapezoid(time, 0, tstep1, tjum, tstep2);

    simulate {
        stop = 0.08;
        output = 1e-4;
        record = (sv.U, sv.h, sv.z);
        sweep Uamp = [2, 8];
    }
}
