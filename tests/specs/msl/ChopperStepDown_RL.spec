import electrical;
import blocks;

/// Modelica.Blocks.Sources.Ramp: `offset` before `startTime`, rising by `height` during
/// `duration`, then held.
component Ramp {
    param height = 1 "height of the ramp";
    param duration = 2 [s] "duration of the ramp";
    param offset = 0 "offset of the output";
    param startTime = 0 [s] "output = offset for time < startTime";
    var y "output";
    y = offset + height*ramp(time, startTime, startTime + duration);
}

/// Modelica.Blocks.Sources.SawTooth: from `offset` up by `amplitude` in each `period` from
/// `startTime`, `offset` before. Only the infinite number of periods (`nperiod = -1`) is
/// written.
component SawTooth {
    param amplitude = 1 "amplitude of the saw tooth";
    param period = 1 [s] "time for one period";
    param nperiod = -1 "number of periods (< 0: infinite)";
    param offset = 0 "offset of the output";
    param startTime = 0 [s] "output = offset for time < startTime";
    var y "output";
    assert nperiod < 0 "only an infinite number of periods (nperiod < 0) is written here";
    y = offset + amplitude*sawtooth(time, period, startTime);
}

/// Modelica.Blocks.Discrete.ZeroOrderHold: the input sampled every `samplePeriod` from
/// `startTime` (the first sample at `startTime`), held in between.
component ZeroOrderHold {
    param samplePeriod = 0.1 [s] "sample period";
    param startTime = 0 [s] "first sample instant";
    var u "input", y "output";
    discrete ySample = 0 "the last sample";
    when sample(startTime, samplePeriod) { ySample := u; }
    y = ySample;
}

/// Modelica.Blocks.Math.Mean: the mean of the input over each period 1/f, updated at the end
/// of each period (0 during the first); `x` integrates the input and is reset to 0 there.
/// `t0` is the MSL's start time of the simulation (a parameter computed at the start there).
component Mean {
    param f = 50 [Hz] "base frequency";
    param x0 = 0 "start value of the integrator state";
    const yGreaterOrEqualZero = 0 "1: the output is known to be >= 0";
    param t0 = 0 [s] "start time of the simulation";
    var u "input", y "output", x "integrator state";
    discrete y_last = 0 "last sampled mean value";
    der(x) = u;
    init x = x0;
    when sample(t0 + 1/f, 1/f) {
        y_last := (if yGreaterOrEqualZero == 0 then f*x else max(0.0, f*x));
        reinit(x, 0);
    }
    y = y_last;
}

/// Modelica.Electrical.PowerConverters.DCDC.Control.Voltage2DutyCycle: a voltage mapped to a
/// duty cycle, `VLim` to 1 (constant limit).
component Voltage2DutyCycle {
    const reciprocal = 0 "1: reciprocal formula between voltage and duty cycle";
    const useBipolarVoltage = 1 "1: bipolar input voltage range";
    param VLim [V] "voltage range limit mapped to dutyCycle = 1 resp. 0";
    var v [V] "voltage (the input)", dutyCycle "duty cycle (the output)";
    dutyCycle = (if reciprocal == 0 then
                     (if useBipolarVoltage == 0 then max(min(v, VLim), 0)/VLim
                      else (max(min(v, VLim), -VLim)/VLim + 1)/2)
                 else 1 - VLim/max(v, VLim));
}

/// Modelica.Electrical.PowerConverters.DCDC.Control.SignalPWM: the duty cycle, limited to
/// [0, 1] and sampled at the switching frequency, compared with a saw tooth of that
/// frequency: `fire = sawtooth < duty cycle` (1 true, 0 false).
component SignalPWM {
    const useConstantDutyCycle = 1 "1: the constant duty cycle, 0: the input dutyCycle";
    param constantDutyCycle = 0 "constant duty cycle";
    param f = 1000 [Hz] "switching frequency";
    param startTime = 0 [s] "start time";
    var dutyCycle "duty cycle (the input, when useConstantDutyCycle = 0)",
        fire [1] "firing PWM signal", notFire [1] "inverted firing signal";
    blocks.Limiter limiter(uMax = 1, uMin = 0);
    ZeroOrderHold zeroOrderHold(startTime = startTime, samplePeriod = 1/f);
    SawTooth sawtooth(period = 1/f, amplitude = 1, nperiod = -1, offset = 0,
                      startTime = startTime);
    limiter.u = (if useConstantDutyCycle == 1 then constantDutyCycle else dutyCycle);
    zeroOrderHold.u = limiter.y;
    fire = (if sawtooth.y < zeroOrderHold.y then 1 else 0);
    notFire = 1 - fire;
}

/// Modelica.Electrical.Analog.Ideal.IdealGTOThyristor: an ideal semiconductor
/// (Interfaces.IdealSemiconductor, `v = s*(if off then 1 else Ron) + Vknee`,
/// `i = s*(if off then Goff else 1) + Goff*Vknee`) with `off = s < 0 or not fire`.
component IdealGTOThyristor extends OnePort {
    param Ron = 1e-5 [Ohm] "forward state-on differential resistance (closed resistance)";
    param Goff = 1e-5 [S] "backward state-off conductance (opened conductance)";
    param Vknee = 0 [V] "forward threshold voltage";
    const unitVoltage = 1 [V];
    const unitCurrent = 1 [A];
    var fire [1] "1: fired (the input)",
        s [1] "position on the characteristic: volts while off, amperes while on";
    v = s*unitCurrent*(if s < 0 or fire < 0.5 then 1 else Ron) + Vknee;
    i = s*unitVoltage*(if s < 0 or fire < 0.5 then Goff else 1) + Goff*Vknee;
}

/// Modelica.Electrical.PowerConverters.DCDC.ChopperStepDown: a GTO from dc_p1 to dc_p2 and a
/// free-wheeling diode from dc_n1 to dc_p2; dc_n1 and dc_n2 joined. The enable logic with
/// its constant enable (`useConstantEnable = true`) fires the GTO with `fire_p and
/// constantEnable`.
component ChopperStepDown {
    param RonTransistor = 1e-05 [Ohm] "transistor closed resistance";
    param GoffTransistor = 1e-05 [S] "transistor opened conductance";
    param VkneeTransistor = 0 [V] "transistor threshold voltage";
    param RonDiode = 1e-05 [Ohm] "closed diode resistance";
    param GoffDiode = 1e-05 [S] "opened diode conductance";
    param VkneeDiode = 0 [V] "diode forward threshold voltage";
    param constantEnable = 1 "1 (true): the firing signal is enabled";
    var v_p1 [V], i_p1 [A], v_n1 [V], i_n1 [A], v_p2 [V], i_p2 [A], v_n2 [V], i_n2 [A],
        fire_p [1] "firing signal (the input)",
        vDC1 [V] "DC voltage side 1", iDC1 [A] "DC current side 1",
        vDC2 [V] "DC voltage side 2", iDC2 [A] "DC current side 2";
    pole dc_p1 = (v_p1, flow i_p1);
    pole dc_n1 = (v_n1, flow i_n1);
    pole dc_p2 = (v_p2, flow i_p2);
    pole dc_n2 = (v_n2, flow i_n2);
    IdealGTOThyristor transistor(Ron = RonTransistor, Goff = GoffTransistor,
                                 Vknee = VkneeTransistor);
    electrical.IdealDiode diode(Ron = RonDiode, Goff = GoffDiode, Vknee = VkneeDiode);
    vDC1 = v_p1 - v_n1;
    iDC1 = i_p1;
    vDC2 = v_p2 - v_n2;
    iDC2 = i_p2;
    transistor.fire = (if fire_p > 0.5 and constantEnable > 0.5 then 1 else 0);
    connect(diode.n, transistor.n);
    connect(transistor.n, dc_p2);
    connect(dc_p1, transistor.p);
    connect(dc_n1, diode.p);
    connect(dc_n1, dc_n2);
}

/// Modelica.Electrical.PowerConverters.Examples.DCDC.ChopperStepDown.ChopperStepDown_RL
/// (with its template ExampleTemplates.ChopperStepDown): a 60 V source switched at 1 kHz by
/// a step-down chopper into an L-C filter and an R-L load; the duty cycle follows a
/// reference voltage ramping from 0 to V0 = 12 V between 25 and 75 ms.
component ChopperStepDown_RL {
    param f = 1000 [Hz] "switching frequency";
    param Vsource = 60 [V] "source voltage";
    param L = 25e-3 [H] "source inductance";
    param C = 20e-6 [F] "smoothing capacitance";
    param dutyCycle = 0.20 "duty cycle";
    param ILoad = 1.2 [A] "load current";
    param RLoad = V0/ILoad [Ohm] "load resistance";
    param V0 = Vsource*dutyCycle [V] "no-load output voltage";
    param LLoad = 0.025 [H] "load inductance";
    electrical.ConstantVoltage constantVoltage(V = Vsource);
    ChopperStepDown chopperStepDown;
    electrical.CurrentSensor currentSensor;
    electrical.VoltageSensor voltageSensor;
    electrical.Ground ground;
    SignalPWM signalPWM(useConstantDutyCycle = 0, constantDutyCycle = dutyCycle, f = f);
    Mean meanCurrent(f = f, x0 = 0);
    Mean meanVoltage(f = f, x0 = 0);
    electrical.Inductor inductor(L = L);
    electrical.Capacitor capacitor(C = C);
    electrical.Resistor loadResistor(R = RLoad);
    electrical.Inductor loadInductor(L = LLoad);
    Voltage2DutyCycle adaptor(reciprocal = 0, useBipolarVoltage = 0, VLim = Vsource);
    Ramp vRef(height = V0, duration = 0.05, offset = 0, startTime = 0.025);
    connect(constantVoltage.p, chopperStepDown.dc_p1);
    connect(constantVoltage.n, chopperStepDown.dc_n1);
    connect(voltageSensor.n, currentSensor.p);
    connect(constantVoltage.n, ground.p);
    meanVoltage.u = voltageSensor.v;
    meanCurrent.u = currentSensor.i;
    chopperStepDown.fire_p = signalPWM.fire;
    connect(chopperStepDown.dc_p2, inductor.p);
    connect(inductor.n, capacitor.p);
    connect(voltageSensor.p, capacitor.p);
    connect(chopperStepDown.dc_n2, capacitor.n);
    connect(capacitor.n, currentSensor.n);
    connect(loadResistor.p, capacitor.p);
    connect(loadInductor.n, currentSensor.p);
    connect(loadResistor.n, loadInductor.p);
    signalPWM.dutyCycle = adaptor.dutyCycle;
    adaptor.v = vRef.y;
    init inductor.i = 0;
    init capacitor.v = V0;
    init loadInductor.i = 0;
    simulate {
        start = 0;
        stop = 0.1;
        output = 1e-05;
        rtol = 1e-6;
        record = (currentSensor.i, meanCurrent.y, voltageSensor.v, meanVoltage.y);
    }
}
