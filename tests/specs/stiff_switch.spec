/// A gas-charged accumulator's pressure law switched by an event where the gas starts to take
/// the oil (a stiff, event-switched law): the native loop halved its stretch toward a failure
/// one round-off past its start for ever; now it stops and the Python backend runs it.
component StiffSwitch {
    param C = 1e-4/1.4e9;
    param G = 1e-8;
    var p1, p2, V, q;
    init p1 = 0;
    init V = -1e-5*5e6/1.4e9;
    C*der(p1) = 9.2e-5 - q;
    q = G*(p1 - p2 - 5e4);
    der(V) = q;
    p2 = (if V > 0 then 5.101325e6*(1e-3/(1e-3 - V))^1.4 - 101325 else 5e6 + 1.4e9*V/1e-5);
    simulate { stop = 10; record = (p1, p2); }
}
