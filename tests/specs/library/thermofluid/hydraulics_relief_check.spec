import hydraulics;

/// A flow source fills a volume until the relief valve cracks, which then holds it at its
/// cracking pressure plus what its gradient needs for the flow; a check valve from the tank
/// into that volume stays shut; another flow source fills a volume drained through a check
/// valve, which opens at its cracking pressure.
component ReliefCheck {
    hydraulics.FlowSource pump(Q = 1e-4);
    hydraulics.Volume line(V = 1e-3, B = 1.4e9);
    hydraulics.ReliefValve relief(p_crack = 1e7, dqdp = 1e-8);
    hydraulics.CheckValve backflow(p_crack = 5e4, dqdp = 1e-8);
    hydraulics.Tank tank;
    connect(pump.port, line.port, relief.P, backflow.b);
    connect(relief.T, backflow.a, tank.port);

    hydraulics.FlowSource pump2(Q = 1e-4);
    hydraulics.Volume line2(V = 1e-3, B = 1.4e9);
    hydraulics.CheckValve check(p_crack = 5e4, dqdp = 1e-8);
    hydraulics.Tank tank2;
    connect(pump2.port, line2.port, check.a);
    connect(check.b, tank2.port);

    simulate {
        stop = 0.5;
        output = 0.0005;
        record = (line.p, relief.q, backflow.q, line2.p, check.q);
    }
}
