import servovalve;

/// Sine sweep of the servo drive's command, 2 Hz to 30 Hz in half a second.
/// The command oscillates by `amp` around `x0` at a frequency rising linearly with time, from the
/// steady state: the amplitude of the position falls and its lag grows as the frequency rises.
component DriveSweep {
    param amp = 0.002 [m] "amplitude of the command";
    param f0 = 2 [Hz] "frequency at the start";
    param f1 = 30 [Hz] "frequency at the end";
    param T = 0.5 [s] "duration of the sweep";
    var f [Hz] "frequency of the command";
    ServoDrive drive;
    f = f0 + (f1 - f0)*time/T;
    drive.x_ref = drive.x0 + amp*sin(2*pi*(f0 + (f1 - f0)*time/(2*T))*time);
    simulate {
        stop = T;
        output = 2e-4;
        init = steady;
        record = (f, drive.x_ref, drive.x, drive.sv.z, drive.p_A, drive.p_B);
    }
}
