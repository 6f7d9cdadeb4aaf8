import servovalve;

/// The spool driven onto its end stop at U = 10 V. U rises during `tstep` to more than the rated
/// stroke needs; with `stops = 1` the spool rests on its stop at zmax = 0.68 mm, the travel without
/// stops shown beside it by the sweep of `sv.sp.zmax` (a stop far away is no stop).
component EndStop {
    param Uamp = 10 [V]       "amplitude of the input voltage";
    param tstep = 0.01 [s]    "rise time of the input voltage";
    Servovalve sv(p1 = 2.1e7, p10 = 1.5e6, stops = 1);
    sv.U = Uamp*ramp(time, 0, tstep);

    simulate {
        stop = 0.06;
        output = 1e-4;
        record = (sv.U, sv.h, sv.z);
        sweep sv.sp.zmax = [6.8e-4, 1];
    }
}
