import servovalve;

/// Fig. 4: step response. U rises linearly to `Uamp` during `tstep`, then stays; a family of
/// curves over the amplitude, at the supply pressure of 21 MPa.
component Fig4 {
    param Uamp = 2 [V]        "amplitude of the input voltage";
    param tstep = 0.01 [s]    "rise time of the input voltage";
    Servovalve sv(p1 = 2.1e7, p10 = 1.5e6);
    sv.U = Uamp*ramp(time, 0, tstep);

    simulate {
        stop = 0.06;
        output = 1e-4;
        record = (sv.U, sv.h, sv.z);
        sweep Uamp = [2, 8];
    }
}
