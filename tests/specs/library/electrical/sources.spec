import electrical;

/// The MSL's voltage and current sources beside their formulas: each voltage source open at
/// its p pin (no current), each current source through a 1 Ohm resistor (its voltage is the
/// current); the amplitude and frequency of the variable sine sources follow ramps.
component Sources {
    electrical.Ground g;
    electrical.CosineVoltage cosV(V = 2, f = 3, phase = 0.5, offset = 1, startTime = 0.1);
    electrical.ExpSineVoltage expSineV(V = 3, f = 2, phase = 0.2, damping = 2, offset = -1,
                                       startTime = 0.2);
    electrical.TrapezoidVoltage trapV(V = 4, rising = 0.1, width = 0.2, falling = 0.15,
                                      period = 0.6, nperiod = 2, offset = 0.5, startTime = 0.1);
    electrical.SawToothVoltage sawV(V = 2, period = 0.3, offset = 1, startTime = 0.05);
    electrical.ExponentialsVoltage expV(vMax = 3, riseTime = 0.4, riseTimeConst = 0.1,
                                        fallTimeConst = 0.2, offset = 0.5, startTime = 0.1);
    electrical.RampVoltage rampV(V = 2);
    electrical.SineVoltageVariableFrequencyAndAmplitude sineVarV(offset = 0.5);
    electrical.CosineVoltageVariableFrequencyAndAmplitude cosVarV(useConstantAmplitude = true,
        constantAmplitude = 2, useConstantFrequency = true, constantFrequency = 3);
    electrical.RampCurrent rampI(I = 3, duration = 0.5, offset = -1, startTime = 0.2);
    electrical.CosineCurrent cosI(I = 2, f = 2, phase = -0.3, offset = 0.5, startTime = 0.1);
    electrical.ExpSineCurrent expSineI(I = 2, f = 3, damping = 1.5, startTime = 0.1);
    electrical.PulseCurrent pulseI(I = 2, width = 30, period = 0.25, nperiod = 3, offset = 1,
                                   startTime = 0.1);
    electrical.TrapezoidCurrent trapI(I = 2, rising = 0.05, width = 0.1, falling = 0.05,
                                      period = 0.3, offset = -0.5, startTime = 0.1);
    electrical.SawToothCurrent sawI(I = 3, period = 0.4, nperiod = 2, startTime = 0.1);
    electrical.ExponentialsCurrent expI(iMax = 2, riseTime = 0.3, riseTimeConst = 0.2,
                                        startTime = 0.05);
    electrical.SineCurrentVariableFrequencyAndAmplitude sineVarI(useConstantFrequency = true,
                                                                 constantFrequency = 2);
    electrical.CosineCurrentVariableFrequencyAndAmplitude cosVarI(useConstantAmplitude = true,
                                                                  constantAmplitude = 3);
    electrical.Resistor r1;
    electrical.Resistor r2;
    electrical.Resistor r3;
    electrical.Resistor r4;
    electrical.Resistor r5;
    electrical.Resistor r6;
    electrical.Resistor r7;
    electrical.Resistor r8;
    electrical.Resistor r9;
    connect(g.p, cosV.n, expSineV.n, trapV.n, sawV.n, expV.n, rampV.n, sineVarV.n, cosVarV.n);
    connect(g.p, rampI.p, cosI.p, expSineI.p, pulseI.p, trapI.p, sawI.p, expI.p, sineVarI.p,
            cosVarI.p);
    connect(rampI.n, r1.p);
    connect(cosI.n, r2.p);
    connect(expSineI.n, r3.p);
    connect(pulseI.n, r4.p);
    connect(trapI.n, r5.p);
    connect(sawI.n, r6.p);
    connect(expI.n, r7.p);
    connect(sineVarI.n, r8.p);
    connect(cosVarI.n, r9.p);
    connect(g.p, r1.n, r2.n, r3.n, r4.n, r5.n, r6.n, r7.n, r8.n, r9.n);
    sineVarV.V = 2 + time;
    sineVarV.f = 1 + 2*time;
    sineVarI.I = 1 + time;
    cosVarI.f = 1 + time;
    simulate {
        stop = 1.5;
        output = 0.001;
        record = (cosV.v, expSineV.v, trapV.v, sawV.v, expV.v, rampV.v, sineVarV.v, cosVarV.v,
                  r1.v, r2.v, r3.v, r4.v, r5.v, r6.v, r7.v, r8.v, r9.v);
    }
}
