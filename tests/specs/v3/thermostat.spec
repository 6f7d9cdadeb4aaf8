/// A room heated by an on/off controller with hysteresis, written as a discrete equation: the
/// heater is on from the start in the cold room (Modelica's OnOffController), and an Integer
/// counts the times it switches on.
component Thermostat {
    param T_set = 20 [K] "set point";
    param band = 2 [K] "half the hysteresis band";
    param P = 2 [K/s] "heating rate when on";
    param k = 0.1 [1/s] "loss rate";
    param T_out = 10 [K] "outside";
    discrete Boolean on "heater on";
    discrete Integer starts = 0 "times the heater switched on";
    var T [K];
    init T = 15;
    der(T) = (if on then P else 0) - k*(T - T_out);
    on = if pre(on) then T < T_set + band else T < T_set - band;
    when edge(on) { starts := starts + 1; }
    simulate { stop = 30; output = 0.5; record = (T, on, starts); }
}
