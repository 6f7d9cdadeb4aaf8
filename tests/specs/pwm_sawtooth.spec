/// Two PWM signals against a sawtooth: each turns on at a sample instant and off where the
/// sawtooth passes its duty cycle, so x integrates exactly d*t. The native loop located some
/// turn-offs where the Python model, which fires the events, evaluated the sawtooth a
/// round-off before the crossing: the event changed nothing and the turn-off was lost.
component Pwm {
    param d = 0.2;
    param f = 1000 [Hz];
    discrete ds = 0;
    discrete Boolean fire;
    when sample(0, 1/f) { ds := d; }
    fire = ds > sawtooth(time, 1/f, 0);
}

component TwoPwm {
    Pwm a(d = 0.2);
    Pwm b(d = 0.5);
    var x;
    init x = 0;
    der(x) = (if a.fire then 1 else 0);
    simulate { stop = 0.03; output = 1e-5; record = (x); }
}
