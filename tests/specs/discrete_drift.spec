/// A body held by static friction: the force never exceeds `f0_max`, so it stays at s = v = 0;
/// `startForward` and `startBackward` stay exactly 0 (no `when` assigns them during the run).
component NativeDiscreteDrift {
    param f0_max = 15.015 [N]; param m = 1 [kg]; param F0 = 10 [N];
    var s [m], v [m/s], a [m/s^2], f [N], sa [N], F [N];
    discrete mode = 0; discrete startForward = 0; discrete startBackward = 0;
    F = F0*sine(time, 0.25, 0);
    v = der(s); a = der(v);
    0 = F - f - m*a;
    a*m = (if mode == 0 and startForward == 0 and startBackward == 0 then 0
           else if startForward == 1 then sa - f0_max else sa + f0_max);
    f = (if mode == 0 and startForward == 0 and startBackward == 0 then sa
         else if startForward == 1 then f0_max else -f0_max);
    when mode == 0 and sa > f0_max { startForward := 1; }
    simulate { stop = 0.3; output = 0.05; record = (s, v, mode, startForward, startBackward); }
}
