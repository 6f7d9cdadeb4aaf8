import electrical;
import powerconverters;

/// Half-wave rectifiers on a 50 Hz, 100 V sine into 10 Ohm: a thyristor fired at 60 degrees
/// conducts until its current falls through zero at 180 degrees; a GTO thyristor conducts
/// only while its firing signal holds (from 2 ms to 6 ms of each period); a diode bridge
/// rectifies both half waves into 20 Ohm.
component Rectifiers {
    param f = 50 [Hz] "line frequency";
    param alpha = pi/3 [rad] "firing angle";
    electrical.SineVoltage source(V = 100, f = f);
    electrical.IdealThyristor thyristor;
    electrical.IdealGTOThyristor gto;
    electrical.Resistor load1(R = 10);
    electrical.Resistor load2(R = 10);
    powerconverters.ACDC.DiodeBridge2Pulse bridge;
    electrical.Resistor load3(R = 20);
    electrical.Ground g;
    connect(source.p, thyristor.p, gto.p);
    connect(thyristor.n, load1.p);
    connect(gto.n, load2.p);
    connect(g.p, source.n, load1.n, load2.n, bridge.ac_n);
    connect(source.p, bridge.ac_p);
    connect(bridge.dc_p, load3.p);
    connect(bridge.dc_n, load3.n);
    thyristor.fire = pulse(time, 1e-3, 1/f, alpha/(2*pi*f)) > 0.5;
    gto.fire = pulse(time, 4e-3, 1/f, 2e-3) > 0.5;
    simulate {
        stop = 0.04;
        output = 2e-5;
        record = (source.v, load1.v, load2.v, thyristor.off, gto.off, bridge.vDC, bridge.iAC,
                  bridge.vAC);
    }
}
