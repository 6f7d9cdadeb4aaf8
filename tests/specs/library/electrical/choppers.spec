import electrical;
import powerconverters;
import thermal;

/// DC/DC converters at 1 kHz: a step-down chopper from 60 V, its duty cycle 0.2 from a 12 V
/// reference through Voltage2DutyCycle, into 10 mH and 5 Ohm (mean output 12 V, 2.4 A); a
/// step-up chopper fed from 20 V through 10 mH at a constant duty cycle of 0.5 into 1 mF and
/// 50 Ohm (mean output 40 V); an H bridge on 100 V at a duty cycle of 0.75 into 10 mH and
/// 10 Ohm (mean output 50 V), its semiconductors' losses into a heat port at 350 K.
component Choppers {
    electrical.ConstantVoltage vin1(V = 60);
    electrical.ConstantVoltage vref(V = 12);
    electrical.VoltageSensor vsense;
    powerconverters.DCDC.Control.Voltage2DutyCycle adaptor(VLim = 60, useBipolarVoltage = false);
    powerconverters.DCDC.Control.SignalPWM pwm1(useConstantDutyCycle = false, f = 1000);
    powerconverters.DCDC.ChopperStepDown down;
    electrical.Inductor l1(L = 10e-3);
    electrical.Resistor r1(R = 5);
    electrical.ConstantVoltage vin2(V = 20);
    electrical.Inductor l2(L = 10e-3);
    powerconverters.DCDC.Control.SignalPWM pwm2(constantDutyCycle = 0.5, f = 1000);
    powerconverters.DCDC.ChopperStepUp up;
    electrical.Capacitor c2(C = 1e-3);
    electrical.Resistor r2(R = 50);
    electrical.ConstantVoltage vin3(V = 100);
    powerconverters.DCDC.Control.SignalPWM pwm3(constantDutyCycle = 0.75, f = 1000);
    powerconverters.DCDC.HBridge bridge(useHeatPort = true);
    thermal.FixedTemperature ambient(T = 350);
    electrical.Inductor l3(L = 10e-3);
    electrical.Resistor r3(R = 10);
    electrical.Ground g;
    connect(vref.p, vsense.p);
    connect(vin1.p, down.dc_p1);
    connect(down.dc_p2, l1.p);
    connect(l1.n, r1.p);
    connect(vin2.p, l2.p);
    connect(l2.n, up.dc_p1);
    connect(up.dc_p2, c2.p, r2.p);
    connect(vin3.p, bridge.dc_p1);
    connect(bridge.dc_p2, l3.p);
    connect(l3.n, r3.p);
    connect(r3.n, bridge.dc_n2);
    connect(bridge.heatPort, ambient.port);
    connect(g.p, vref.n, vsense.n, vin1.n, down.dc_n1, down.dc_n2, r1.n, vin2.n, up.dc_n1,
            up.dc_n2, c2.n, r2.n, vin3.n, bridge.dc_n1);
    adaptor.v = vsense.v;
    pwm1.dutyCycle = adaptor.dutyCycle;
    down.fire_p = pwm1.fire;
    up.fire_p = pwm2.fire;
    bridge.fire_p = pwm3.fire;
    bridge.fire_n = pwm3.notFire;
    init l1.i = 2.4 - 0.48;  // each at the start of its periodic steady state
    init l2.i = 1.1;
    init c2.v = 40.2;
    init l3.i = 0;
    simulate {
        stop = 0.03;
        output = 1e-4;
        events = true;
        record = (down.vDC2, l1.i, up.vDC2, l2.i, c2.v, bridge.vDC2, bridge.iDC2, l3.i,
                  bridge.powerDC1, bridge.powerDC2, bridge.LossPower, ambient.Q, pwm1.fire,
                  adaptor.dutyCycle);
    }
}
