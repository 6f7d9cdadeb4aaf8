import servovalve;

/// Fig. 5 as surfaces (the paper's Process 3D): the step response at U = 8 V over the supply
/// pressure from 7 to 21 MPa.
component Fig5Surface {
    param Uamp = 8 [V]        "amplitude of the input voltage";
    param tstep = 0.01 [s]    "rise time of the input voltage";
    param p1 = 2.1e7 [Pa]     "supply pressure";
    Servovalve sv(p1 = p1, p10 = 1.5e6);
    sv.U = Uamp*ramp(time, 0, tstep);

    simulate {
        stop = 0.06;
        output = 1e-4;
        record = (sv.U, sv.h, sv.z);
        sweep p1 = linspace(7e6, 21e6, 8);
    }
}
