/// A body put on its stop by `reinit` leaves it at once: the crossing function s - s_stop is
/// exactly 0 after the `reinit` and moves less than an ulp for a while; the native loop located
/// the crossing where a finer integration had rounded it back onto 0, fired nothing there and
/// stalled (the Python backend took over). Now the event is where the crossing was seen.
component ReinitOntoThreshold {
    param s_stop = -0.4;
    var s, v;
    discrete Integer stopped "1 while at the stop";
    init s = 0;
    init v = -5;
    der(s) = v;
    der(v) = -500*(s - s_stop - 0.15);
    stopped = (if s <= s_stop then 1 else 0);
    when stopped != 0 { reinit(s, s_stop); reinit(v, 0); }
    simulate { stop = 0.2; output = 0.001; record = (s, v, stopped); }
}
