import electrical;

/// Modelica.Electrical.Analog.Examples.Rectifier: a B6 bridge of ideal diodes fed by three
/// phases through line inductors, loaded by a DC current; the diodes switch at events, and the
/// inductors of the star form a cut set that index reduction handles.
component Rectifier {
    param VAC = 400 [V] "RMS line-to-line";
    param f = 50 [Hz] "line frequency";
    param LAC = 60e-6 [H] "line inductor";
    param Ron = 1e-3 [Ohm] "diode forward resistance";
    param Goff = 1e-3 [S] "diode backward conductance";
    param Vknee = 2 [V] "diode threshold voltage";
    param CDC = 15e-3 [F] "DC capacitance";
    param IDC = 500 [A] "load current";
    param tstop = 0.1 [s] "end of the run";
    electrical.SineVoltage SineVoltage1(f = f, V = VAC*sqrt(2/3));
    electrical.SineVoltage SineVoltage2(f = f, phase = -2/3*pi, V = VAC*sqrt(2/3));
    electrical.SineVoltage SineVoltage3(f = f, phase = -4/3*pi, V = VAC*sqrt(2/3));
    electrical.Inductor Inductor1(L = LAC);
    electrical.Inductor Inductor2(L = LAC);
    electrical.Inductor Inductor3(L = LAC);
    electrical.IdealDiode IdealDiode1(Ron = Ron, Goff = Goff, Vknee = Vknee);
    electrical.IdealDiode IdealDiode2(Ron = Ron, Goff = Goff, Vknee = Vknee);
    electrical.IdealDiode IdealDiode3(Ron = Ron, Goff = Goff, Vknee = Vknee);
    electrical.IdealDiode IdealDiode4(Ron = Ron, Goff = Goff, Vknee = Vknee);
    electrical.IdealDiode IdealDiode5(Ron = Ron, Goff = Goff, Vknee = Vknee);
    electrical.IdealDiode IdealDiode6(Ron = Ron, Goff = Goff, Vknee = Vknee);
    electrical.Capacitor Capacitor1(C = 2*CDC);
    electrical.Capacitor Capacitor2(C = 2*CDC);
    electrical.Ground Ground1;
    electrical.ConstantCurrent SignalCurrent1(I = IDC);
    connect(SineVoltage1.n, SineVoltage2.n, SineVoltage3.n);
    connect(SineVoltage1.p, Inductor1.p);
    connect(SineVoltage2.p, Inductor2.p);
    connect(SineVoltage3.p, Inductor3.p);
    connect(Inductor1.n, IdealDiode1.p, IdealDiode4.n);
    connect(Inductor2.n, IdealDiode2.p, IdealDiode5.n);
    connect(Inductor3.n, IdealDiode3.p, IdealDiode6.n);
    connect(IdealDiode1.n, IdealDiode2.n, IdealDiode3.n, Capacitor1.p, SignalCurrent1.p);
    connect(IdealDiode4.p, IdealDiode5.p, IdealDiode6.p, Capacitor2.n, SignalCurrent1.n);
    connect(Capacitor1.n, Capacitor2.p, Ground1.p);
    init Inductor2.i = 0;
    init Inductor3.i = 0;
    initial {
        Capacitor1.v = VAC*sqrt(2)/2;
        Capacitor2.v = VAC*sqrt(2)/2;
    }
    simulate {
        start = 0;
        stop = tstop;
        output = 1e-05;
        rtol = 1e-6;
        record = (Capacitor1.v, Capacitor2.v, Inductor2.i, Inductor3.i);
    }
}
