// Hydraulic components parameterized from catalogue values, as a Hopsan or Amesim user does:
// a valve by its nominal flow at its nominal pressure drop, a pump by its displacement and
// efficiencies, an accumulator by its precharge. Ports carry the gauge pressure p [Pa] and, as a
// flow, the volumetric flow rate q [m^3/s] into the element (as the circuit elements); shafts
// are flanges of `rotational`: the angle phi [rad] and, as a flow, the torque tau [N*m] into
// the element.

package hydraulics;

import rotational;

/// The signed square root of a turbulent orifice, `sign(dp)*sqrt(abs(dp))`, with a laminar
/// region below the transition `dp_tr`: there the cubic `dp/(4*sqrt(dp_tr))*(5 - (dp/dp_tr)^2)`,
/// which meets the root at `dp_tr` with the same value and slope (a continuous derivative, and
/// exactly the root above `dp_tr`; the root's branch never sees less than `dp_tr`, so that its
/// slope stays finite where it is not taken).
fn signedRoot(dp, dp_tr) = if noEvent(abs(dp) < dp_tr) then dp/(4*sqrt(dp_tr))*(5 - (dp/dp_tr)^2)
                           else sign(dp)*sqrt(max(abs(dp), dp_tr));

/// A sharp-edged orifice: `q = Cd*A*sqrt(2*abs(dp)/rho)` with the sign of `dp`, turbulent, and
/// laminar below `dp_tr` (the root's cubic continuation there, so that the law and its slope
/// are continuous through `dp = 0`).
component Orifice {
    param Cd = 0.61 [1] "discharge coefficient";
    param A = 1e-6 [m^2] "area of the orifice";
    param rho = 853 [kg/m^3] "density of the oil (HLP32 at 40 degC)";
    param dp_tr = 1e4 [Pa] "pressure drop below which the flow turns laminar";
    var p_a [Pa], q_a [m^3/s] "flow into port a", p_b [Pa], q_b [m^3/s] "flow into port b",
        dp [Pa] "pressure drop a -> b", q [m^3/s] "flow a -> b";
    pole a = (p_a, flow q_a) at left;
    pole b = (p_b, flow q_b) at right;
    dp = p_a - p_b;
    q = Cd*A*sqrt(2/rho)*signedRoot(dp, dp_tr);
    q_a = q;
    q_b = -q;
}

/// A 4/3 proportional directional valve with closed centre, from its datasheet: each metering
/// edge passes `Q_nom` at the drop `dp_nom` when fully open, `q = Q_nom*a*sqrt(dp/dp_nom)`
/// (laminar below `dp_tr`), its opening `a` = (x - lap)/(1 - lap) beyond the lap, 0 within;
/// every edge also leaks laminarly, so that the centred valve with A and B blocked leaks `Q_leak`
/// from P to T at `dp_leak`. The spool position `x` follows the command `u` (-1 ... 1, +1 opens
/// P-A and B-T) as a second-order lag of natural frequency `f0` and damping `D`.
component ProportionalValve43 {
    param Q_nom = 6.667e-4 [m^3/s] "nominal flow of one metering edge, fully open (40 l/min)";
    param dp_nom = 5e5 [Pa] "pressure drop of one edge at which Q_nom is rated (5 bar: the catalogue's 10 bar valve drop over two edges)";
    param lap = 0 [1] "lap of each edge as a fraction of the stroke: > 0 overlap (a dead band), < 0 underlap";
    param Q_leak = 1e-6 [m^3/s] "leakage P to T of the centred valve with A and B blocked, at dp_leak (60 cm^3/min)";
    param dp_leak = 1e7 [Pa] "pressure drop P to T at which Q_leak is rated (100 bar)";
    param f0 = 60 [Hz] "natural frequency of the spool (where it lags 90 deg)";
    param D = 0.8 [1] "damping ratio of the spool";
    param dp_tr = 1e4 [Pa] "pressure drop below which an edge's flow turns laminar";
    param w0 = 2*pi*f0 [rad/s] "natural angular frequency of the spool";
    param G_leak = Q_leak/dp_leak [m^3/(s*Pa)] "laminar leakage conductance of each edge";
    var u [1] "command signal, the input: -1 ... 1", x [1] "spool position, a fraction of the stroke",
        v [1/s] "spool velocity",
        p_P [Pa], q_P [m^3/s] "flow into P", p_T [Pa], q_T [m^3/s] "flow into T",
        p_A [Pa], q_A [m^3/s] "flow into A", p_B [Pa], q_B [m^3/s] "flow into B",
        a_PA [1] "opening of edge P-A", a_BT [1] "opening of edge B-T",
        a_PB [1] "opening of edge P-B", a_AT [1] "opening of edge A-T",
        q_PA [m^3/s] "flow P to A", q_AT [m^3/s] "flow A to T",
        q_PB [m^3/s] "flow P to B", q_BT [m^3/s] "flow B to T";
    pole P = (p_P, flow q_P);
    pole T = (p_T, flow q_T);
    pole A = (p_A, flow q_A);
    pole B = (p_B, flow q_B);
    assert lap > -1 and lap < 1 "the lap is a fraction of the stroke, between -1 and 1";
    der(x) = v;
    der(v) = w0^2*(min(max(u, -1), 1) - x) - 2*D*w0*v;
    a_PA = max(min(x, 1) - lap, 0)/(1 - lap);
    a_BT = a_PA;
    a_PB = max(-max(x, -1) - lap, 0)/(1 - lap);
    a_AT = a_PB;
    q_PA = Q_nom*a_PA*signedRoot(p_P - p_A, dp_tr)/sqrt(dp_nom) + G_leak*(p_P - p_A);
    q_AT = Q_nom*a_AT*signedRoot(p_A - p_T, dp_tr)/sqrt(dp_nom) + G_leak*(p_A - p_T);
    q_PB = Q_nom*a_PB*signedRoot(p_P - p_B, dp_tr)/sqrt(dp_nom) + G_leak*(p_P - p_B);
    q_BT = Q_nom*a_BT*signedRoot(p_B - p_T, dp_tr)/sqrt(dp_nom) + G_leak*(p_B - p_T);
    q_P = q_PA + q_PB;
    q_T = -q_AT - q_BT;
    q_A = q_AT - q_PA;
    q_B = q_BT - q_PB;
    init x = 0;
    init v = 0;
}

/// A four-way servovalve, critically lapped, from its datasheet: at the rated current `I_r` it
/// passes the rated flow `Q_r` at the rated valve pressure drop `dp_r`, which the flow path's
/// two metering edges share (`dp_r/2` each; laminar below `dp_tr`), less in proportion to the
/// spool position. The spool `x` follows `i/I_r` as a second-order lag whose phase is -90 deg at
/// `f90` (its natural frequency), of damping `D`; the centred valve leaks `Q_leak` at a supply
/// of `dp_r`, A and B blocked.
component ServovalveDatasheet {
    param Q_r = 6.333e-4 [m^3/s] "rated flow at the rated current and the rated valve pressure drop (38 l/min)";
    param dp_r = 7e6 [Pa] "rated valve pressure drop, over both edges of the flow path (70 bar)";
    param I_r = 0.015 [A] "rated current";
    param f90 = 120 [Hz] "frequency at which the spool lags 90 deg";
    param D = 0.7 [1] "damping ratio of the spool";
    param Q_leak = 1e-6 [m^3/s] "internal leakage of the centred valve, A and B blocked, at a supply of dp_r (60 cm^3/min)";
    param dp_tr = 1e4 [Pa] "pressure drop below which an edge's flow turns laminar";
    param w90 = 2*pi*f90 [rad/s] "natural angular frequency of the spool";
    param G_leak = Q_leak/dp_r [m^3/(s*Pa)] "laminar leakage conductance of each edge";
    var i [A] "coil current, the input", x [1] "spool position, 1 at the rated current",
        v [1/s] "spool velocity",
        p_P [Pa], q_P [m^3/s] "flow into P", p_T [Pa], q_T [m^3/s] "flow into T",
        p_A [Pa], q_A [m^3/s] "flow into A", p_B [Pa], q_B [m^3/s] "flow into B",
        a_PA [1] "opening of edges P-A and B-T", a_PB [1] "opening of edges P-B and A-T",
        q_PA [m^3/s] "flow P to A", q_AT [m^3/s] "flow A to T",
        q_PB [m^3/s] "flow P to B", q_BT [m^3/s] "flow B to T";
    pole P = (p_P, flow q_P);
    pole T = (p_T, flow q_T);
    pole A = (p_A, flow q_A);
    pole B = (p_B, flow q_B);
    der(x) = v;
    der(v) = w90^2*(i/I_r - x) - 2*D*w90*v;
    a_PA = max(min(x, 1), 0);
    a_PB = max(min(-x, 1), 0);
    q_PA = Q_r*a_PA*signedRoot(p_P - p_A, dp_tr)/sqrt(dp_r/2) + G_leak*(p_P - p_A);
    q_AT = Q_r*a_PB*signedRoot(p_A - p_T, dp_tr)/sqrt(dp_r/2) + G_leak*(p_A - p_T);
    q_PB = Q_r*a_PB*signedRoot(p_P - p_B, dp_tr)/sqrt(dp_r/2) + G_leak*(p_P - p_B);
    q_BT = Q_r*a_PA*signedRoot(p_B - p_T, dp_tr)/sqrt(dp_r/2) + G_leak*(p_B - p_T);
    q_P = q_PA + q_PB;
    q_T = -q_AT - q_BT;
    q_A = q_AT - q_PA;
    q_B = q_BT - q_PB;
    init x = 0;
    init v = 0;
}

/// A fixed-displacement pump from its datasheet: turning at `n` revolutions a second it
/// delivers `Q = eta_v*D*n` from its suction port a to its pressure port b and takes the torque
/// `D*(p_b - p_a)/(2*pi*eta_hm)` at its shaft (the efficiencies as rated, for pumping forward).
component FixedDisplacementPump {
    param D = 1e-5 [m^3] "displacement per revolution (10 cm^3/rev)";
    param eta_v = 0.95 [1] "volumetric efficiency";
    param eta_hm = 0.9 [1] "hydro-mechanical efficiency";
    var p_a [Pa] "suction pressure", q_a [m^3/s] "flow into port a",
        p_b [Pa] "delivery pressure", q_b [m^3/s] "flow into port b",
        phi [rad] "shaft angle", tau [N*m] "torque into the shaft's flange",
        w [rad/s] "shaft speed", n [1/s] "revolutions a second", dp [Pa] "pressure rise p_b - p_a",
        Q [m^3/s] "flow delivered from a to b";
    pole a = (p_a, flow q_a) at left;
    pole b = (p_b, flow q_b) at right;
    pole flange = (phi, flow tau);
    assert eta_v > 0 and eta_v <= 1 and eta_hm > 0 and eta_hm <= 1 "efficiencies lie in (0, 1]";
    w = der(phi);
    n = w/(2*pi);
    dp = p_b - p_a;
    Q = eta_v*D*n;
    q_a = Q;
    q_b = -Q;
    tau = D*dp/(2*pi*eta_hm);
}

/// A fixed-displacement motor from its datasheet: turning at `n` revolutions a second it takes
/// `Q = D*n/eta_v` in at port a and returns it at port b, and drives its shaft with the torque
/// `eta_hm*D*(p_a - p_b)/(2*pi)` (the efficiencies as rated, for motoring forward).
component FixedDisplacementMotor {
    param D = 1e-5 [m^3] "displacement per revolution (10 cm^3/rev)";
    param eta_v = 0.95 [1] "volumetric efficiency";
    param eta_hm = 0.9 [1] "hydro-mechanical efficiency";
    var p_a [Pa] "inlet pressure", q_a [m^3/s] "flow into port a",
        p_b [Pa] "outlet pressure", q_b [m^3/s] "flow into port b",
        phi [rad] "shaft angle", tau [N*m] "torque into the shaft's flange",
        w [rad/s] "shaft speed", n [1/s] "revolutions a second", dp [Pa] "pressure drop p_a - p_b",
        Q [m^3/s] "flow through the motor from a to b", tau_m [N*m] "torque the motor drives its shaft with";
    pole a = (p_a, flow q_a) at left;
    pole b = (p_b, flow q_b) at right;
    pole flange = (phi, flow tau);
    assert eta_v > 0 and eta_v <= 1 and eta_hm > 0 and eta_hm <= 1 "efficiencies lie in (0, 1]";
    w = der(phi);
    n = w/(2*pi);
    dp = p_a - p_b;
    Q = D*n/eta_v;
    q_a = Q;
    q_b = -Q;
    tau_m = eta_hm*D*dp/(2*pi);
    tau = -tau_m;
}

/// A pressure relief valve from its datasheet: closed below the cracking pressure `p_crack`
/// (of P over T), above it the flow P to T grows with the pressure by the gradient `dqdp` (the
/// catalogue's p-Q curve), `q = dqdp*max(p_P - p_T - p_crack, 0)`: continuous, so opening is
/// no event (a valve that settles on its cracking pressure would chatter on one).
component ReliefValve {
    param p_crack = 1e7 [Pa] "cracking pressure (100 bar)";
    param dqdp = 1e-9 [m^3/(s*Pa)] "flow-pressure gradient above the cracking pressure (6 l/min per bar)";
    var p_P [Pa], q_P [m^3/s] "flow into P", p_T [Pa], q_T [m^3/s] "flow into T",
        dp [Pa] "pressure difference P - T", q [m^3/s] "flow P to T";
    pole P = (p_P, flow q_P);
    pole T = (p_T, flow q_T);
    dp = p_P - p_T;
    q = dqdp*max(dp - p_crack, 0);
    q_P = q;
    q_T = -q;
}

/// A check valve from its datasheet: it lets oil from a to b once the pressure difference
/// exceeds the cracking pressure `p_crack`, `q = dqdp*max(p_a - p_b - p_crack, 0)`, and blocks
/// the other way: continuous, so opening is no event (a check valve closes asymptotically as
/// what it fills reaches its pressure, and an event there would chatter).
component CheckValve {
    param p_crack = 5e4 [Pa] "cracking pressure (0.5 bar)";
    param dqdp = 1e-8 [m^3/(s*Pa)] "flow-pressure gradient above the cracking pressure (60 l/min per bar)";
    var p_a [Pa], q_a [m^3/s] "flow into port a", p_b [Pa], q_b [m^3/s] "flow into port b",
        dp [Pa] "pressure difference a - b", q [m^3/s] "flow a to b";
    pole a = (p_a, flow q_a) at left;
    pole b = (p_b, flow q_b) at right;
    dp = p_a - p_b;
    q = dqdp*max(dp - p_crack, 0);
    q_a = q;
    q_b = -q;
}

/// A gas-charged accumulator (bladder or piston) from its datasheet: its gas, of volume `V0` at
/// the precharge pressure `p0`, is compressed polytropically by the oil it takes in,
/// `(p + p_atm)*V_gas^n = (p0 + p_atm)*V0^n` (absolute pressures; the port's is gauge). Below
/// the precharge it is empty, and the oil volume `V_dead` at its port holds the pressure with
/// the compressibility of oil. The pressure is continuous where the two meet (`V = 0`), only
/// its slope changes, so that is no event.
component Accumulator {
    param V0 = 1e-3 [m^3] "gas volume at the precharge pressure (the accumulator's size)";
    param p0 = 5e6 [Pa] "precharge pressure of the gas (gauge)";
    param n = 1.4 [1] "polytropic exponent (1: isothermal, 1.4: adiabatic)";
    param p_atm = 101325 [Pa] "ambient pressure, to turn gauge pressures absolute";
    param B = 1.4e9 [Pa] "bulk modulus of the oil";
    param V_dead = 1e-5 [m^3] "oil volume at the port";
    param p_start = 0 [Pa] "pressure at the start";
    param V_start = (if p_start > p0 then V0*(1 - ((p0 + p_atm)/(p_start + p_atm))^(1/n))
                     else V_dead*(p_start - p0)/B) [m^3] "oil volume taken in at the start";
    var p [Pa] "pressure (gauge)", q [m^3/s] "flow into the accumulator",
        V [m^3] "oil volume taken in (below 0: the empty accumulator's port oil less compressed than at the precharge)",
        V_gas [m^3] "gas volume";
    pole port = (p, flow q);
    assert V < V0 "the accumulator is full of oil";
    der(V) = q;
    V_gas = V0 - max(V, 0);
    p = (if noEvent(V > 0) then (p0 + p_atm)*(V0/V_gas)^n - p_atm else p0 + B*V/V_dead);
    init V = V_start;
}
