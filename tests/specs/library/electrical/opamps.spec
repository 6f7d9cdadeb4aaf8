import electrical;

/// Operational amplifiers: an inverting amplifier of gain -10 on an ideal 3-pin op-amp; a
/// non-inverting one of gain 11 on an ideal op-amp limited by +-5 V at its VMax, VMin pins; an
/// inverting one of gain -3 on an OpAmpLimited fed through its supply pins with +-12 V; an
/// OpAmpLimited in open loop with a first-order rise of 1 ms after a 0.1 mV step at 0.1 s.
component OpAmps {
    electrical.SineVoltage source(V = 1, f = 1, phase = 0.3);
    electrical.IdealOpAmp3Pin ideal;
    electrical.Resistor r1(R = 1000);
    electrical.Resistor r2(R = 10000);
    electrical.IdealOpAmpLimited limited;
    electrical.ConstantVoltage vmax(V = 5);
    electrical.ConstantVoltage vmin(V = -5);
    electrical.Resistor r3(R = 1000);
    electrical.Resistor r4(R = 10000);
    electrical.OpAmpLimited supplied(useSupply = true);
    electrical.ConstantVoltage vps(V = 12);
    electrical.ConstantVoltage vns(V = -12);
    electrical.SineVoltage big(V = 5, f = 1);
    electrical.Resistor r5(R = 1000);
    electrical.Resistor r6(R = 3000);
    electrical.Resistor rload(R = 500);
    electrical.OpAmpLimited lag(useFirstOrder = true, Tau = 1e-3);
    electrical.StepVoltage small(V = 1e-4, startTime = 0.1);
    electrical.Ground g;
    connect(source.p, r1.p, limited.in_p);
    connect(r1.n, r2.p, ideal.in_n);
    connect(r2.n, ideal.out);
    connect(limited.out, r4.p);
    connect(r4.n, r3.p, limited.in_n);
    connect(vmax.p, limited.VMax);
    connect(vmin.p, limited.VMin);
    connect(big.p, r5.p);
    connect(r5.n, r6.p, supplied.in_n);
    connect(r6.n, supplied.out, rload.p);
    connect(vps.p, supplied.s_p);
    connect(vns.p, supplied.s_n);
    connect(small.p, lag.in_p);
    connect(g.p, source.n, ideal.in_p, r3.n, vmax.n, vmin.n, big.n, supplied.in_p, rload.n,
            vps.n, vns.n, small.n, lag.in_n);
    simulate {
        stop = 1;
        output = 1e-3;
        record = (source.v, big.v, ideal.v_out, limited.v_out, supplied.v_out, supplied.i_s,
                  vps.i, vns.i, lag.v_out);
    }
}
