import servovalve;

/// Step response of the servo drive, without and against a load force of 2 kN.
/// The command steps by `dx` at 10 ms, from the steady state at `x0`.
component DriveStep {
    param dx = 0.01 [m] "height of the position step";
    param tstop = 0.15 [s] "end of the run";
    ServoDrive drive;
    drive.x_ref = drive.x0 + dx*step(time, 0.01);
    simulate {
        stop = tstop;
        output = 1e-4;
        init = steady;
        record = (drive.x_ref, drive.x, drive.sv.U, drive.sv.z, drive.p_A, drive.p_B);
        sweep drive.F_load = [0, 2000];
    }
}
