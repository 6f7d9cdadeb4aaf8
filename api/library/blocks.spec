// Signal blocks: inputs `u`, outputs `y`, no units of their own (a block passes on what it is
// given). An input is a variable the block leaves undetermined: the model around it gives the
// equation (`gain.u = sensor.s;`).

package blocks;

/// A gain: `y = k*u`.
component Gain {
    param k = 1 "gain";
    var u "input", y "output";
    y = k*u;
}

/// The weighted sum of two inputs: `y = k1*u1 + k2*u2`.
component Add {
    param k1 = 1 "weight of u1";
    param k2 = 1 "weight of u2";
    var u1 "first input", u2 "second input", y "output";
    y = k1*u1 + k2*u2;
}

/// The weighted sum of `nin` inputs (MSL Math.Sum): `y = sum(k[i]*u[i])`.
component Sum {
    const n = 2 "the old name of nin, kept for one release"; const nin = n "number of inputs";
    param k[nin] = 1 "weights";
    var u[nin] "inputs", y "output";
    y = sum(k[i]*u[i] for i in 1:nin);
}

/// An integrator: `der(y) = k*u`, starting at `y_start`.
component Integrator {
    param k = 1 "gain";
    param y_start = 0 "output at the start";
    var u "input", y "output (the state)";
    der(y) = k*u;
    init y = y_start;
}

/// A first-order lag: `T*der(y) = k*u - y`, starting at `y_start`.
component FirstOrder {
    param k = 1 "gain";
    param T = 1 [s] "time constant";
    param y_start = 0 "output at the start";
    var u "input", y "output (the state)";
    T*der(y) = k*u - y;
    init y = y_start;
}

/// A transfer function `y/u = (b[1]*s^(nb-1) + ... + b[nb]) / (a[1]*s^(na-1) + ... + a[na])`
/// (`nb <= na`, `na >= 2`), in controllable canonical form: `x[na-1]` is the denominator's
/// partial state and `x[1]` its highest derivative; every state starts at 0.
component TransferFunction {
    const na = 2 "number of denominator coefficients";
    const nb = 1 "number of numerator coefficients";
    param a[na] = 1 "denominator coefficients, highest power of s first";
    param b[nb] = 1 "numerator coefficients, highest power of s first";
    var u "input", y "output", x[na - 1] "states";
    a[1]*der(x[1]) = u - sum(a[i + 1]*x[i] for i in 1:na - 1);
    for k in 2:na - 1 { der(x[k]) = x[k - 1]; }
    y = sum(b[j]*x[na - 1 - nb + j] for j in 1 + max(0, nb - na + 1):nb)
        + (if nb == na then b[1] else 0)*der(x[1]);
    init x = 0;
}

/// A PI controller: `y = k*(u + x)`, `der(x) = u/T`.
component PI {
    param k = 1 "gain";
    param T = 1 [s] "integral time";
    param x_start = 0 "integral state at the start";
    var u "control error", y "output", x "integral state";
    der(x) = u/T;
    y = k*(u + x);
    init x = x_start;
}

/// A PID controller with a limited output and anti-windup (after Modelica's LimPID):
/// `v = k*(e_p + xi + D)`, `y = min(max(v, yMin), yMax)`, the integral `Ti*der(xi) =
/// controlError + (y - v)/(k*Ni)` (back-calculation: while the output is limited, the integral
/// is pulled back), the derivative `D = Td*s/(1 + s*Td/Nd)` of `wd*u_s - u_m`.
component LimPID {
    param k = 1 "gain";
    param Ti = 0.5 [s] "integral time";
    param Td = 0.1 [s] "derivative time";
    param Nd = 10 "gain of the derivative's high-frequency limit";
    param Ni = 0.9 "anti-windup gain (smaller: faster pull-back)";
    param wp = 1 "setpoint weight of the proportional part";
    param wd = 0 "setpoint weight of the derivative part";
    param yMax = 1 "upper output limit";
    param yMin = -yMax "lower output limit";
    var u_s "setpoint", u_m "measurement", y "output", v "unlimited output", xi "integral state",
        xd "derivative filter state", D "derivative part", controlError "u_s - u_m", err "old name";
    controlError = u_s - u_m; err = controlError;
    v = k*(wp*u_s - u_m + xi + D);
    y = min(max(v, yMin), yMax);
    Ti*der(xi) = controlError + (y - v)/(k*Ni);
    Td/Nd*der(xd) = wd*u_s - u_m - xd;
    D = Nd*(wd*u_s - u_m - xd);
    init xi = 0;
    init xd = wd*u_s - u_m;
}

/// A limiter: `y = min(max(u, uMin), uMax)`.
component Limiter {
    param uMax = 1 "upper limit";
    param uMin = -uMax "lower limit";
    var u "input", y "output";
    y = min(max(u, uMin), uMax);
}

/// On-off control with hysteresis (MSL Blocks.Logical.OnOffController): `y` is on (true) while
/// `u` is below `reference - bandwidth/2`, off above `reference + bandwidth/2`, and in between as
/// it was. A discrete equation, evaluated at the start too: a cold room is heated from t = 0
/// (`pre(y)` at the start is `pre_y_start`).
component OnOffController {
    param bandwidth = 0.1 "width of the hysteresis";
    param Boolean pre_y_start = false "pre(y) at the start";
    var u "the measured value", reference "the wanted value";
    discrete Boolean y = pre_y_start "on";
    y = pre(y) and u < reference + bandwidth/2 or u < reference - bandwidth/2;
}

// The prototype low-pass filters, cut-off 1 rad/s and -3 dB there (10^(-3/20)): the real
// poles `s + cr` and the conjugate pairs `s^2 + c1*s + c0`, pair i of order n. The Bessel
// filter's are the roots of the Bessel polynomial scaled to that cut-off, tabulated for orders
// 1 to 10 (tests/test_library.py computes them again and checks every digit). Outside the table
// (no such pole) they are 1, not 0: the compiler builds every branch of Filter's `if`s, and the
// branches that a filter's constants rule out must still be finite.

fn bessel_cr(n) =
    if n == 1 then 1.0023772930076 else
    if n == 3 then 1.324753371005305 else
    if n == 5 then 1.504727116195999 else
    if n == 7 then 1.687152315898449 else
    if n == 9 then 1.859705083528246 else 1;
fn bessel_c0(n, i) =
    if n == 2 and i == 1 then 1.623605350946004 else
    if n == 3 and i == 1 then 2.102183777825954 else
    if n == 4 and i == 1 then 2.051816892713444 else
    if n == 4 and i == 2 then 2.578832115373476 else
    if n == 5 and i == 1 then 2.42999671501087 else
    if n == 5 and i == 2 then 3.091248681498557 else
    if n == 6 and i == 1 then 2.58097242919449 else
    if n == 6 and i == 2 then 2.8626236829387 else
    if n == 6 and i == 3 then 3.639779431028718 else
    if n == 7 and i == 1 then 2.955624760647524 else
    if n == 7 and i == 2 then 3.332193957702006 else
    if n == 7 and i == 3 then 4.214310373395024 else
    if n == 8 and i == 1 then 3.173478881348068 else
    if n == 8 and i == 2 then 3.367746267368136 else
    if n == 8 and i == 3 then 3.827683914075451 else
    if n == 8 and i == 4 then 4.806482961976376 else
    if n == 9 and i == 1 then 3.540212589781998 else
    if n == 9 and i == 2 then 3.806878338873398 else
    if n == 9 and i == 3 then 4.34257361638649 else
    if n == 9 and i == 4 then 5.411279628028858 else
    if n == 10 and i == 1 then 3.786774443596154 else
    if n == 10 and i == 2 then 3.935764173750192 else
    if n == 10 and i == 3 then 4.266981209081331 else
    if n == 10 and i == 4 then 4.87283570357456 else
    if n == 10 and i == 5 then 6.025740927311518 else 1;
fn bessel_c1(n, i) =
    if n == 2 and i == 1 then 2.206992535745876 else
    if n == 3 and i == 1 then 2.098108723184281 else
    if n == 4 and i == 1 then 2.744436760029377 else
    if n == 4 and i == 2 then 1.99354182025205 else
    if n == 5 and i == 1 then 2.766186582483626 else
    if n == 5 and i == 2 then 1.918426763465486 else
    if n == 6 and i == 1 then 3.148117580804469 else
    if n == 6 and i == 2 then 2.768233112471283 else
    if n == 6 and i == 3 then 1.864355108270338 else
    if n == 7 and i == 1 then 3.229406695310622 else
    if n == 7 and i == 2 then 2.762364884641998 else
    if n == 7 and i == 3 then 1.822743450191124 else
    if n == 8 and i == 1 then 3.520667040466775 else
    if n == 8 and i == 2 then 3.279328046527515 else
    if n == 8 and i == 3 then 2.752255817523805 else
    if n == 8 and i == 4 then 1.788711713143918 else
    if n == 9 and i == 1 then 3.620384922279788 else
    if n == 9 and i == 2 then 3.31031919935702 else
    if n == 9 and i == 3 then 2.739750345013327 else
    if n == 9 and i == 4 then 1.759736247150182 else
    if n == 10 and i == 1 then 3.861707639454843 else
    if n == 10 and i == 2 then 3.690574101674633 else
    if n == 10 and i == 3 then 3.329196798059238 else
    if n == 10 and i == 4 then 2.725950450653496 else
    if n == 10 and i == 5 then 1.734418908564835 else 1;

/// A filter of order `order` (Modelica's Blocks.Continuous.Filter, normalized) of the
/// characteristic `analogFilter` (1 critical damping, 2 Bessel, 3 Butterworth, 4 Chebyshev I of
/// pass-band ripple `A_ripple`) and the type `filterType`: 1 low pass and 2 high pass, -3 dB at
/// `f_cut` and `gain` at frequency 0 or at high frequencies; 3 band pass and 4 band stop, -3 dB at
/// `f_min` and `f_cut` and `gain` (band pass) or 0 (band stop) at their geometric mean. As there,
/// real poles come first, each `der(x) = r*(x - input)` with output `x` (`input - x` for a high
/// pass), then the conjugate pairs (a band filter has `order` of them, `2*order` states), each
/// two states in their eigenvalue form `der(x1) = a*x1 - b*x2 + ku*input`,
/// `der(x2) = b*x1 + a*x2` with output `k1*x1 + k2*x2` (plus the input for a high pass or a band
/// stop); each section feeds the next, and every state starts at rest (steady state).
component Filter {
    const analogFilter = 1 "1: critical damping, 2: Bessel, 3: Butterworth, 4: Chebyshev I";
    const filterType = 1 "1: low pass, 2: high pass, 3: band pass, 4: band stop";
    const order = 2 "order of the filter";
    const ncr = (if analogFilter == 1 then order else (1 - (-1)^order)/2)
        "real poles of the prototype";
    const nc0 = (order - ncr)/2 "conjugate pole pairs of the prototype";
    const nr = (if filterType >= 3 then 0 else ncr) "first-order sections";
    const na = (if filterType >= 3 then order else nc0) "second-order sections";
    const nx = nr + 2*na "number of states: order, or 2*order for a band filter";
    param f_cut = 1 [Hz] "cut-off frequency (the upper band frequency of a band filter)";
    param gain = 1 "gain in the pass band (at 0, high frequencies or the band's centre)";
    param A_ripple = 0.5 "pass-band ripple of the Chebyshev filter, dB";
    param f_min = 0 [Hz] "lower band frequency of a band pass or band stop";
    param w_cut = 2*pi*f_cut [rad/s] "cut-off angular frequency";
    var u "input", y "output", x[nx] "states", uu[nr + na + 1] "input of each section",
        r "eigenvalue of the real poles", a[max(na, 1)] "real parts of the pairs' eigenvalues",
        b[max(na, 1)] "their imaginary parts", ku[max(na, 1)] "the pairs' input gains",
        k1[max(na, 1)] "the pairs' output gains of x1", k2[max(na, 1)] "and of x2";
    fn chebyshev_eps() = sqrt(10^(A_ripple/10) - 1);
    fn chebyshev_fac() = log(1/chebyshev_eps() + sqrt(1/chebyshev_eps()^2 + 1))/order;
    // the Chebyshev filter is normalized by the frequency where it is -3 dB down, in closed
    // form from the Chebyshev polynomial: cosh(acosh(T)/order)
    fn chebyshev_T() = sqrt(((1 + (1 - ncr)*chebyshev_eps()^2)*10^0.3 - 1)/chebyshev_eps()^2);
    fn chebyshev_alpha() = cosh(log(chebyshev_T() + sqrt(chebyshev_T()^2 - 1))/order);
    fn chebyshev_angle(i) = (2*i - 1 + ncr)*pi/(2*order);
    // the prototype low pass, cut-off 1 rad/s: real poles s + cr, pairs s^2 + c1(i)*s + c0(i)
    fn cr() =
        if analogFilter == 1 then 1/sqrt(10^(3/10/order) - 1) else
        if analogFilter == 2 then bessel_cr(order) else
        if analogFilter == 3 then 1 else
        sinh(chebyshev_fac())/chebyshev_alpha();
    fn c0(i) =
        if analogFilter == 2 then bessel_c0(order, i) else
        if analogFilter == 3 then 1 else
        (cosh(chebyshev_fac())^2 - cos(chebyshev_angle(i))^2)/chebyshev_alpha()^2;
    fn c1(i) =
        if analogFilter == 2 then bessel_c1(order, i) else
        if analogFilter == 3 then -2*cos(pi*(0.5 + (i - 0.5)/order)) else
        2*sinh(chebyshev_fac())*cos(chebyshev_angle(i))/chebyshev_alpha();
    // a band filter: s -> (s + 1/s)/w_band (band pass) or w_band/(s + 1/s) (band stop) at the
    // centre w0; prototype pair i becomes the sections s^2 + (c/alpha)*s + 1/alpha^2 and
    // s^2 + c*alpha*s + alpha^2, where q = alpha^2 + 1/alpha^2 solves q^2 - g*q + h^2 - 4 - 2*g
    // = 0 and c = h/sqrt(q + 2) (the MSL's bandPassAlpha in closed form; g = c0*w^2, h = c1*w,
    // w = w_band for the band pass, w_band/c0 for the band stop)
    fn w0() = 2*pi*sqrt(f_min*f_cut);
    fn w_band() = (f_cut - f_min)/sqrt(f_min*f_cut);
    fn g(i) = if filterType == 3 then c0(i)*w_band()^2 else w_band()^2/c0(i);
    fn h(i) = if filterType == 3 then c1(i)*w_band() else c1(i)*w_band()/c0(i);
    fn q(i) = (g(i) + sqrt((g(i) + 4)^2 - 4*h(i)^2))/2;
    fn z(i) = (q(i) - sqrt(q(i)^2 - 4))/2;   // alpha^2
    fn pr(k) = div(k - ncr + 1, 2);
    // section k: the denominator s^2 + s1(k)*s + s0(k), its eigenvalues a[k] +- j*b[k]
    fn s0(k) =
        if filterType == 1 then c0(k)*w_cut^2 else
        if filterType == 2 then w_cut^2/c0(k) else
        if k <= ncr then w0()^2 else
        if mod(k - ncr, 2) == 1 then w0()^2/z(pr(k)) else w0()^2*z(pr(k));
    fn s1(k) =
        if filterType == 1 then c1(k)*w_cut else
        if filterType == 2 then w_cut*c1(k)/c0(k) else
        if k <= ncr then (if filterType == 3 then w0()*cr()*w_band() else w0()*w_band()/cr()) else
        w0()*h(pr(k))/sqrt(q(pr(k)) + 2)*(if mod(k - ncr, 2) == 1 then 1/sqrt(z(pr(k)))
                                           else sqrt(z(pr(k))));
    // the band pass's numerator cn*s per section: gain 1 at the centre
    fn cn(k) = w_band()*w0()*(if k <= ncr then cr() else sqrt(c0(pr(k))));
    assert analogFilter != 2 or order <= 10 "the Bessel filter is tabulated for orders 1 to 10";
    assert filterType <= 2 or f_min > 0 and f_min < f_cut
        "a band pass or band stop needs 0 < f_min < f_cut";
    for k in 1:na {
        assert s0(k) > s1(k)^2/4 "no conjugate complex poles in this band filter: try another kind";
    }
    // the coefficients, computed once (the MSL's protected parameters r, a, b, ku, k1, k2)
    r = if filterType == 1 then -cr()*w_cut else -w_cut/cr();
    for k in 1:na {
        a[k] = -s1(k)/2;
        b[k] = sqrt(s0(k) - s1(k)^2/4);
        ku[k] = (a[k]^2 + b[k]^2)/b[k];
        k1[k] = if filterType == 1 then 0 else
                if filterType == 3 then cn(k)/ku[k] else 2*a[k]/ku[k];
        k2[k] = if filterType == 1 then 1 else
                if filterType == 2 then (a[k]^2 - b[k]^2)/(a[k]^2 + b[k]^2) else
                if filterType == 3 then cn(k)*a[k]/(b[k]*ku[k]) else
                (w0()^2 + a[k]^2 - b[k]^2)/(b[k]*ku[k]);
    }
    for k in na + 1:1 { a[k] = 0; b[k] = 0; ku[k] = 0; k1[k] = 0; k2[k] = 0; }   // no pairs
    uu[1] = u;
    for i in 1:nr {
        der(x[i]) = r*(x[i] - uu[i]);
        uu[i + 1] = (if filterType == 2 then uu[i] - x[i] else x[i]);
    }
    for k in 1:na {
        der(x[nr + 2*k - 1]) = a[k]*x[nr + 2*k - 1] - b[k]*x[nr + 2*k] + ku[k]*uu[nr + k];
        der(x[nr + 2*k]) = b[k]*x[nr + 2*k - 1] + a[k]*x[nr + 2*k];
        uu[nr + k + 1] = k1[k]*x[nr + 2*k - 1] + k2[k]*x[nr + 2*k]
                         + (if filterType == 2 or filterType == 4 then uu[nr + k] else 0);
    }
    y = gain*uu[nr + na + 1];
    initial { for i in 1:nx { der(x[i]) = 0; } }
}

// ---- Sources (Modelica.Blocks.Sources) --------------------------------------------------------

/// The common part of the signal sources (MSL Interfaces.SignalSource): an output `y`, its
/// `offset` and the `startTime` before which `y = offset`.
component SignalSource {
    param offset = 0 "offset of the output";
    param startTime = 0 [s] "output = offset for time < startTime";
    var y "output";
}

/// A constant signal (MSL Sources.Constant): `y = k`.
component Constant {
    param k "the constant output value";
    var y "output";
    y = k;
}

/// A step (MSL Sources.Step): `y = offset` before `startTime`, `offset + height` from then on.
component Step extends SignalSource {
    param height = 1 "height of the step";
    y = offset + (if time < startTime then 0 else height);
}

/// A ramp (MSL Sources.Ramp): `offset` before `startTime`, then rising linearly by `height`
/// during `duration` (a step if 0), then held at `offset + height`.
component Ramp extends SignalSource {
    param height = 1 "height of the ramp";
    param duration [s] "duration of the ramp (0 gives a step)";
    y = offset + height*ramp(time, startTime, startTime + duration);
}

/// A sine (MSL Sources.Sine): `y = offset + amplitude*sin(2*pi*f*(time - startTime) + phase)`
/// from `startTime`, `offset` before (`offset + amplitude*sin(phase)` if `continuous`).
component Sine extends SignalSource {
    param amplitude = 1 "amplitude of the sine";
    param f [Hz] "frequency of the sine";
    param phase = 0 [rad] "phase of the sine";
    param Boolean continuous = false "true: start at offset + amplitude*sin(phase)";
    y = offset + amplitude*(if time < startTime then (if continuous then sin(phase) else 0)
                            else sin(2*pi*f*(time - startTime) + phase));
}

/// A cosine (MSL Sources.Cosine): `y = offset + amplitude*cos(2*pi*f*(time - startTime) +
/// phase)` from `startTime`, `offset` before (`offset + amplitude*cos(phase)` if `continuous`).
component Cosine extends SignalSource {
    param amplitude = 1 "amplitude of the cosine";
    param f [Hz] "frequency of the cosine";
    param phase = 0 [rad] "phase of the cosine";
    param Boolean continuous = false "true: start at offset + amplitude*cos(phase)";
    y = offset + amplitude*(if time < startTime then (if continuous then cos(phase) else 0)
                            else cos(2*pi*f*(time - startTime) + phase));
}

/// An exponentially damped sine (MSL Sources.ExpSine): from `startTime`,
/// `y = offset + amplitude*exp(-damping*(time - startTime))*sin(2*pi*f*(time - startTime) +
/// phase)`, `offset` before.
component ExpSine extends SignalSource {
    param amplitude = 1 "amplitude of the sine";
    param f [Hz] "frequency of the sine";
    param phase = 0 [rad] "phase of the sine";
    param damping [1/s] "damping coefficient of the sine";
    y = offset + (if time < startTime then 0 else amplitude*exp(-damping*(time - startTime))
                  *sin(2*pi*f*(time - startTime) + phase));
}

/// A pulse train (MSL Sources.Pulse): `offset + amplitude` for the first `width` percent of
/// every `period` from `startTime`, else `offset`; after `nperiod` periods (if >= 0) `offset`.
component Pulse extends SignalSource {
    param amplitude = 1 "amplitude of the pulse";
    param width = 50 "width of the pulse in % of the period";
    param period [s] "time of one period";
    param Integer nperiod = -1 "number of periods (< 0: infinitely many)";
    y = offset + (if nperiod < 0 or time < startTime + nperiod*period then
                      amplitude*pulse(time, width/100*period, period, startTime) else 0);
}

/// A saw tooth (MSL Sources.SawTooth): from `startTime` rising from `offset` to `offset +
/// amplitude` in every `period`, back at the period's end; after `nperiod` periods (if >= 0)
/// `offset`.
component SawTooth extends SignalSource {
    param amplitude = 1 "amplitude of the saw tooth";
    param period [s] "time of one period";
    param Integer nperiod = -1 "number of periods (< 0: infinitely many)";
    y = offset + (if nperiod < 0 or time < startTime + nperiod*period then
                      amplitude*sawtooth(time, period, startTime) else 0);
}

/// A trapezoid train (MSL Sources.Trapezoid): in every `period` from `startTime`, rising from
/// `offset` by `amplitude` during `rising`, held for `width`, falling during `falling`, then
/// `offset` for the rest of the period; after `nperiod` periods (if >= 0) `offset`.
component Trapezoid extends SignalSource {
    param amplitude = 1 "amplitude of the trapezoid";
    param rising = 0 [s] "rising duration";
    param width = 0.5 [s] "width duration (held at offset + amplitude)";
    param falling = 0 [s] "falling duration";
    param period [s] "time of one period";
    param Integer nperiod = -1 "number of periods (< 0: infinitely many)";
    y = offset + (if nperiod < 0 or time < startTime + nperiod*period then
                      amplitude*trapezoid(time, startTime, rising, width, falling, period) else 0);
}

/// A signal linear between the rows of a table (MSL Sources.TimeTable): `table` holds `nrow`
/// rows (time, value) one after the other (the MSL's matrix row by row, its first time 0), read
/// at `(time - shiftTime)/timeScale` from `startTime` on (`offset` before), with a jump where a
/// time is written twice (the later row from that time) and the first or last two rows'
/// straight line outside them. Every row's time is a time event.
component TimeTable extends SignalSource {
    const nrow = 2 "number of rows of the table";
    param table[2*nrow] "the rows (time, value), one after the other";
    param timeScale = 1 [s] "time scale of the table's first column";
    param shiftTime = startTime [s] "shift of the table's first column";
    fn tau() = (time - shiftTime)/timeScale;
    assert nrow == 1 or table[1] == 0 "the first time of the table must be 0";
    // row i's time table[2*i - 1], its value table[2*i]; segment i is rows i to i + 1
    y = offset + (if time < startTime then 0 else table[2] + sum(
        (if table[2*i + 1] <= table[2*i - 1] then (if tau() >= table[2*i + 1] then 1 else 0)
         else if i < nrow - 1 and tau() >= table[2*i + 1] then 1
         else if i > 1 and tau() < table[2*i - 1] then 0
         else (tau() - table[2*i - 1])/(table[2*i + 1] - table[2*i - 1]
                                         + (if table[2*i + 1] <= table[2*i - 1] then 1 else 0)))
        *(table[2*i + 2] - table[2*i]) for i in 1:nrow - 1));
}

/// Outputs interpolated in time in a table (MSL Sources.CombiTimeTable, the table given inline):
/// `table` holds `nrow` rows of `ncol` columns one after the other (the MSL's matrix row by row),
/// the time first, then the value of `y[j]` in column `j + 1`, read at
/// `(time - shiftTime)/timeScale` from `startTime` on (`y = offset` before). `smoothness` 1
/// (LinearSegments) is linear between rows, 3 (ConstantSegments) holds each row up to the next;
/// a time written twice is a jump; outside the rows `extrapolation` 1 (HoldLastPoint) holds the
/// end rows, 2 (LastTwoPoints) continues the end segments' straight lines. Every row's time is a
/// time event. For a table in a CSV file, use `table(time, "file.csv", "column")` in an equation
/// or drive a variable with `polesynth run --input`.
component CombiTimeTable {
    const nrow = 2 "number of rows of the table";
    const ncol = 2 "number of columns of the table: the time and ncol - 1 outputs";
    const smoothness = 1 "1: LinearSegments, 3: ConstantSegments";
    const extrapolation = 2 "1: HoldLastPoint, 2: LastTwoPoints";
    param table[nrow*ncol] "the rows (time, value of y[1], ...), one after the other";
    param offset[ncol - 1] = 0 "offsets of the outputs";
    param startTime = 0 [s] "y = offset for time < startTime";
    param shiftTime = startTime [s] "shift of the table's first column";
    param timeScale = 1 [s] "time scale of the table's first column";
    param t_min = timeScale*table[1] [s] "the first time of the table";
    param t_max = timeScale*table[(nrow - 1)*ncol + 1] [s] "the last time of the table";
    var y[ncol - 1] "outputs";
    fn tau() = (time - shiftTime)/timeScale;
    assert smoothness == 1 or smoothness == 3
        "smoothness is 1 (LinearSegments) or 3 (ConstantSegments)";
    assert extrapolation == 1 or extrapolation == 2
        "extrapolation is 1 (HoldLastPoint) or 2 (LastTwoPoints)";
    // row i's time table[(i - 1)*ncol + 1], y[j]'s value table[(i - 1)*ncol + 1 + j]
    for j in 1:ncol - 1 {
        y[j] = offset[j] + (if time < startTime then 0 else table[1 + j] + sum(
            (if smoothness == 3 or table[i*ncol + 1] <= table[(i - 1)*ncol + 1] then
                 (if tau() >= table[i*ncol + 1] then 1 else 0)
             else if (extrapolation == 1 or i < nrow - 1) and tau() >= table[i*ncol + 1] then 1
             else if (extrapolation == 1 or i > 1) and tau() < table[(i - 1)*ncol + 1] then 0
             else (tau() - table[(i - 1)*ncol + 1])
                  /(table[i*ncol + 1] - table[(i - 1)*ncol + 1]
                    + (if table[i*ncol + 1] <= table[(i - 1)*ncol + 1] then 1 else 0)))
            *(table[i*ncol + 1 + j] - table[(i - 1)*ncol + 1 + j]) for i in 1:nrow - 1));
    }
}

// ---- Continuous (Modelica.Blocks.Continuous) --------------------------------------------------

/// An integrator whose output stays within its limits (MSL Continuous.LimIntegrator):
/// `der(y) = k*u`, but 0 while `y` is above `outMax` and `k*u > 0` or below `outMin` and
/// `k*u < 0`; reaching a limit is an event (with `strict`, none: noEvent), `y` starts at
/// `y_start`.
component LimIntegrator {
    param k = 1 "integrator gain";
    param outMax "upper limit of the output";
    param outMin = -outMax "lower limit of the output";
    param y_start = 0 "output at the start (within the limits)";
    const Boolean strict = false "true: the limits with noEvent (no events)";
    var u "input", y "output (the state)";
    der(y) = if strict then
                 (if noEvent(y < outMin and k*u < 0 or y > outMax and k*u > 0) then 0 else k*u)
             else (if y < outMin and k*u < 0 or y > outMax and k*u > 0 then 0 else k*u);
    init y = y_start;
}

/// An approximate derivative (MSL Continuous.Derivative): `y = k/T*(u - x)` with
/// `der(x) = (u - x)/T`, so `y/u = k*s/(1 + T*s)`; the state starts at `x_start`.
component Derivative {
    param k = 1 "gain";
    param T = 0.01 [s] "time constant (T > 0)";
    param x_start = 0 "state at the start";
    var u "input", y "output", x "state";
    der(x) = if abs(k) < 1e-15 then 0 else (u - x)/T;
    y = if abs(k) < 1e-15 then 0 else k/T*(u - x);
    init x = x_start;
}

/// A second-order transfer function (MSL Continuous.SecondOrder),
/// `y/u = k/((s/w)^2 + 2*D*(s/w) + 1)`: `der(y) = yd`, `der(yd) = w*(w*(k*u - y) - 2*D*yd)`,
/// starting at `y_start`, `yd_start`.
component SecondOrder {
    param k = 1 "gain";
    param w "angular frequency";
    param D "damping";
    param y_start = 0 "output at the start";
    param yd_start = 0 "derivative of the output at the start";
    var u "input", y "output", yd "derivative of the output";
    der(y) = yd;
    der(yd) = w*(w*(k*u - y) - 2*D*yd);
    init y = y_start;
    init yd = yd_start;
}

/// A linear state space system (MSL Continuous.StateSpace): `der(x) = A*x + B*u`,
/// `y = C*x + D*u`, the matrices given row by row (`A[(i - 1)*nx + j]` is the MSL's A[i, j]),
/// the states starting at `x_start`.
component StateSpace {
    const nx = 2 "number of states";
    const nin = 1 "number of inputs";
    const nout = 1 "number of outputs";
    param A[nx*nx] = [1, 0, 0, 1] "matrix A, row by row";
    param B[nx*nin] = [1, 1] "matrix B, row by row";
    param C[nout*nx] = [1, 1] "matrix C, row by row";
    param D[nout*nin] = 0 "matrix D, row by row";
    param x_start[nx] = 0 "states at the start";
    var u[nin] "inputs", y[nout] "outputs", x[nx] "states";
    for i in 1:nx {
        der(x[i]) = sum(A[(i - 1)*nx + j]*x[j] for j in 1:nx)
                    + sum(B[(i - 1)*nin + j]*u[j] for j in 1:nin);
        init x[i] = x_start[i];
    }
    for i in 1:nout {
        y[i] = sum(C[(i - 1)*nx + j]*x[j] for j in 1:nx)
               + sum(D[(i - 1)*nin + j]*u[j] for j in 1:nin);
    }
}

/// The derivative of the input (MSL Continuous.Der): `y = der(u)`, differentiated analytically
/// (the planner differentiates the equations that give `u`).
component Der {
    var u "input", y "output";
    y = der(u);
}

/// A low-pass Butterworth filter of order `n` (MSL Continuous.LowpassButterworth), -3 dB at
/// `f`: `m = n div 2` second-order sections `der(x1) = x2`,
/// `der(x2) = w^2*(z - x1) - 2*D*w*x2` with the Butterworth dampings
/// `D = sin(pi/n*(i - 1/2))`, and for odd `n` a first-order section `der(xr) = w*(z - xr)`; the
/// states start at `x1_start`, `x2_start`, `xr_start`.
component LowpassButterworth {
    const n = 2 "order of the filter";
    const m = (n - (1 - (-1)^n)/2)/2 "number of second-order sections";
    param f [Hz] "cut-off frequency";
    param w = 2*pi*f [rad/s] "cut-off angular frequency";
    param x1_start[max(m, 1)] = 0 "states 1 of the second-order sections at the start";
    param x2_start[max(m, 1)] = 0 "states 2 of the second-order sections at the start";
    param xr_start = 0 "state of the real pole at the start (odd order)";
    var u "input", y "output", x1[max(m, 1)] "states 1 of the second-order sections (der(x1) = x2)",
        x2[max(m, 1)] "states 2 of the second-order sections",
        xr "state of the real pole (odd order; 0 for an even one)", z[m + 1] "section inputs";
    z[1] = u;
    for i in 1:m {
        der(x1[i]) = x2[i];
        der(x2[i]) = w^2*(z[i] - x1[i]) - 2*sin(pi/n*(i - 0.5))*w*x2[i];
        z[i + 1] = x1[i];
        init x1[i] = x1_start[i];
        init x2[i] = x2_start[i];
    }
    for i in m + 1:max(m, 1) { x1[i] = 0; x2[i] = 0; }   // order 1: no second-order section
    der(xr) = if 2*m == n then -w*xr else w*(z[m + 1] - xr);
    init xr = if 2*m == n then 0 else xr_start;
    y = if 2*m == n then z[m + 1] else xr;
}

/// A low-pass filter of order `n` with critical damping (MSL Continuous.CriticalDamping):
/// `n` equal first-order sections `der(x[i]) = w*(x[i - 1] - x[i])` (`x[0] = u`), `y = x[n]`,
/// with `w = 2*pi*f/sqrt(2^(1/n) - 1)` (`normalized`: -3 dB at `f`) or `2*pi*f`; the states
/// start at `x_start`.
component CriticalDamping {
    const n = 2 "order of the filter";
    param f [Hz] "cut-off frequency";
    param Boolean normalized = true "true: -3 dB at f, else every section's corner at f";
    param x_start[n] = 0 "states at the start";
    param w = 2*pi*f/(if normalized then sqrt(2^(1/n) - 1) else 1) [rad/s]
        "angular frequency of each section";
    var u "input", y "output", x[n] "states";
    der(x[1]) = (u - x[1])*w;
    for i in 2:n { der(x[i]) = (x[i - 1] - x[i])*w; }
    for i in 1:n { init x[i] = x_start[i]; }
    y = x[n];
}

// ---- Math (Modelica.Blocks.Math) --------------------------------------------------------------

/// The difference of a command and a feedback (MSL Math.Feedback): `y = u1 - u2`.
component Feedback {
    var u1 "commanded input", u2 "feedback input", y "output";
    y = u1 - u2;
}

/// The weighted sum of three inputs (MSL Math.Add3): `y = k1*u1 + k2*u2 + k3*u3`.
component Add3 {
    param k1 = 1 "weight of u1";
    param k2 = 1 "weight of u2";
    param k3 = 1 "weight of u3";
    var u1 "first input", u2 "second input", u3 "third input", y "output";
    y = k1*u1 + k2*u2 + k3*u3;
}

/// The product of two inputs (MSL Math.Product): `y = u1*u2`.
component Product {
    var u1 "first input", u2 "second input", y "output";
    y = u1*u2;
}

/// The quotient of two inputs (MSL Math.Division): `y = u1/u2`.
component Division {
    var u1 "dividend", u2 "divisor", y "output";
    y = u1/u2;
}

/// The absolute value (MSL Math.Abs): `y = abs(u)`; with `generateEvent` the sign change of `u`
/// is an event.
component Abs {
    const Boolean generateEvent = false "true: an event where u changes sign";
    var u "input", y "output";
    y = if generateEvent then (if u >= 0 then u else -u) else abs(u);
}

/// The sign (MSL Math.Sign): `y = 1` for `u > 0`, `-1` for `u < 0`, 0 at 0; with
/// `generateEvent` its changes are events.
component Sign {
    const Boolean generateEvent = false "true: an event where u changes sign";
    var u "input", y "output";
    y = if generateEvent then (if u > 0 then 1 else if u < 0 then -1 else 0) else sign(u);
}

/// The square root (MSL Math.Sqrt): `y = sqrt(u)`, `u >= 0`.
component Sqrt {
    var u "input (not negative)", y "output";
    y = sqrt(u);
}

/// The larger of two inputs (MSL Math.Max): `y = max(u1, u2)`.
component Max {
    var u1 "first input", u2 "second input", y "output";
    y = max(u1, u2);
}

/// The smaller of two inputs (MSL Math.Min): `y = min(u1, u2)`.
component Min {
    var u1 "first input", u2 "second input", y "output";
    y = min(u1, u2);
}

/// The mean of the input over each period `1/f` (MSL Math.Mean): `der(x) = u`, and at the end of
/// every period (`sample(1/f, 1/f)`, periods counted from time 0) `y := f*x` (0 at least if
/// `yGreaterOrEqualZero`) and `x` starts again from 0; `y` holds `y0` over the first period.
component Mean {
    param f [Hz] "base frequency";
    param x0 = 0 "integral at the start";
    param y0 = 0 "output over the first period";
    param Boolean yGreaterOrEqualZero = false "true: the output is never below 0";
    var u "input", y "output", x "integral of the input over the period";
    discrete y_last = y0 "the last period's mean";
    der(x) = u;
    init x = x0;
    when sample(1/f, 1/f) {
        y_last := if yGreaterOrEqualZero then max(0, f*x) else f*x;
        reinit(x, 0);
    }
    y = y_last;
}

// ---- Nonlinear (Modelica.Blocks.Nonlinear) ----------------------------------------------------

/// A limiter with variable limits (MSL Nonlinear.VariableLimiter): `y = u` between `limit2`
/// and `limit1`, else the limit it passed (events; with `strict`, noEvent).
component VariableLimiter {
    const Boolean strict = false "true: the limits with noEvent (no events)";
    var u "input", limit1 "upper limit", limit2 "lower limit", y "output";
    assert limit1 >= limit2 "the limits are inconsistent: limit1 < limit2";
    y = if strict then
            (if noEvent(u > limit1) then limit1 else if noEvent(u < limit2) then limit2 else u)
        else (if u > limit1 then limit1 else if u < limit2 then limit2 else u);
}

/// A dead zone (MSL Nonlinear.DeadZone): `y = 0` between `uMin` and `uMax`, else `u - uMax`
/// above, `u - uMin` below.
component DeadZone {
    param uMax "upper limit of the dead zone";
    param uMin = -uMax "lower limit of the dead zone";
    var u "input", y "output";
    assert uMax >= uMin "the limits of the dead zone are inconsistent: uMax < uMin";
    y = if u > uMax then u - uMax else if u < uMin then u - uMin else 0;
}

/// A fixed delay (MSL Nonlinear.FixedDelay): `y = delay(u, delayTime)`, the input as it was
/// `delayTime` ago, and before the start plus `delayTime` the input's value at the start.
component FixedDelay {
    param delayTime = 1 [s] "delay time of the output with respect to the input";
    var u "input", y "output";
    y = delay(u, delayTime);
}

/// A slew rate limiter (MSL Nonlinear.SlewRateLimiter): `der(y) = (u - y)/Td`, that rate held
/// within `[Falling, Rising]` (events; with `strict`, noEvent). `initType` 2 (SteadyState)
/// starts at `y = u`, 3 or 4 (InitialState, InitialOutput) at `y_start`.
component SlewRateLimiter {
    param Rising = 1 "maximum rising slew rate, 1/s";
    param Falling = -Rising "maximum falling slew rate (negative), 1/s";
    param Td = 0.001 [s] "derivative time constant";
    const initType = 2 "2: SteadyState (y = u), 3: InitialState, 4: InitialOutput (y = y_start)";
    param y_start = 0 "output at the start (initType 3, 4)";
    const Boolean strict = false "true: the limits with noEvent (no events)";
    var u "input", y "output", val "unlimited rate (u - y)/Td";
    assert initType >= 2 and initType <= 4 "initType is 2, 3 or 4";
    val = (u - y)/Td;
    der(y) = if strict then
                 (if noEvent(val < Falling) then Falling
                  else if noEvent(val > Rising) then Rising else val)
             else (if val < Falling then Falling else if val > Rising then Rising else val);
    initial { y = (if initType == 2 then u else y_start); }
}

// ---- Discrete (Modelica.Blocks.Discrete) ------------------------------------------------------

/// An ideal sampler (MSL Discrete.Sampler): at `startTime + k*samplePeriod` (and at the start)
/// `y := u`, held in between; 0 before `startTime`.
component Sampler {
    param samplePeriod [s] "sample period";
    param startTime = 0 [s] "first sample instant";
    var u "input";
    discrete y = 0 "output: the last sample";
    when {sample(startTime, samplePeriod), initial()} {
        y := if time >= startTime then u else y;
    }
}

/// A zero-order hold (MSL Discrete.ZeroOrderHold): the input sampled at
/// `startTime + k*samplePeriod` (and at the start), `ySample := u`, and `y = pre(ySample)`
/// held in between; 0 before `startTime`.
component ZeroOrderHold {
    param samplePeriod [s] "sample period";
    param startTime = 0 [s] "first sample instant";
    var u "input", y "output";
    discrete ySample = 0 "the last sample";
    when {sample(startTime, samplePeriod), initial()} {
        ySample := if time >= startTime then u else ySample;
    }
    y = pre(ySample);
}

/// A unit delay (MSL Discrete.UnitDelay): at every sample instant `startTime + k*samplePeriod`,
/// `y` takes the input of the sample before (`y(k) = u(k - 1)`); `y_start` until the second
/// instant.
component UnitDelay {
    param samplePeriod [s] "sample period";
    param startTime = 0 [s] "first sample instant";
    param y_start = 0 "output until the second sample instant";
    var u "input";
    discrete y = y_start "output", u_last = y_start "the input at the last sample instant";
    when sample(startTime, samplePeriod) {
        y := u_last;
        u_last := u;
    }
}

// ---- Logical (Modelica.Blocks.Logical): Boolean signals are discrete Boolean variables ---------

/// A Boolean of a Real with hysteresis (MSL Logical.Hysteresis): `y` turns true where `u` rises
/// above `uHigh`, false where it falls below `uLow`, and stays as it was in between:
/// `y = not pre(y) and u > uHigh or pre(y) and u >= uLow` (`pre(y)` at the start: `pre_y_start`).
component Hysteresis {
    param uLow "y turns false where u falls below uLow";
    param uHigh "y turns true where u rises above uHigh";
    param Boolean pre_y_start = false "pre(y) at the start";
    var u "input";
    discrete Boolean y = pre_y_start "output";
    assert uHigh > uLow "the limits of the hysteresis are wrong: uHigh <= uLow";
    y = not pre(y) and u > uHigh or pre(y) and u >= uLow;
}

/// A switch between two Real signals (MSL Logical.Switch): `y = if u2 then u1 else u3`.
component Switch {
    var u1 "input taken while u2", u3 "input taken while not u2", y "output";
    discrete Boolean u2 "the switch";
    y = if u2 then u1 else u3;
}

/// A comparison with a threshold (MSL Logical.GreaterThreshold): `y = u > threshold`.
component GreaterThreshold {
    param threshold = 0 "the threshold";
    var u "input";
    discrete Boolean y "output";
    y = u > threshold;
}

/// A comparison with a threshold (MSL Logical.LessThreshold): `y = u < threshold`.
component LessThreshold {
    param threshold = 0 "the threshold";
    var u "input";
    discrete Boolean y "output";
    y = u < threshold;
}

/// A comparison of two inputs (MSL Logical.Greater): `y = u1 > u2`.
component Greater {
    var u1 "first input", u2 "second input";
    discrete Boolean y "output";
    y = u1 > u2;
}

/// A comparison of two inputs (MSL Logical.Less): `y = u1 < u2`.
component Less {
    var u1 "first input", u2 "second input";
    discrete Boolean y "output";
    y = u1 < u2;
}

/// A logical and (MSL Logical.And): `y = u1 and u2`.
component And {
    discrete Boolean u1 "first input", u2 "second input", y "output";
    y = u1 and u2;
}

/// A logical or (MSL Logical.Or): `y = u1 or u2`.
component Or {
    discrete Boolean u1 "first input", u2 "second input", y "output";
    y = u1 or u2;
}

/// A logical not (MSL Logical.Not): `y = not u`.
component Not {
    discrete Boolean u "input", y "output";
    y = not u;
}

/// A timer (MSL Logical.Timer): the time since the input last turned true while it is true,
/// 0 while it is false: `when u { entryTime := time; }`, `y = if u then time - entryTime else 0`.
component Timer {
    discrete Boolean u "input";
    var y "output: the time since u turned true";
    discrete entryTime = 0 [s] "when u last turned true";
    when u { entryTime := time; }
    y = if u then time - entryTime else 0;
}

/// A set-reset flip-flop (MSL Logical.RSFlipFlop), two nor gates and a `pre`: `Q` turns true
/// on `S`, false on `R` (both: false), and holds while neither; `QI` is its inverse, except
/// that both are false while `S` and `R` are true. `Q = not (QI or R)`, `QI = pre(nor_y)`,
/// `nor_y = not (S or Q)`; `Q` starts at `Qini`.
component RSFlipFlop {
    param Boolean Qini = false "start value of Q";
    discrete Boolean S "set", R "reset";
    discrete Boolean Q = Qini "output", QI = not Qini "inverted output",
        nor_y = not Qini "the first nor gate's output";
    QI = pre(nor_y);
    nor_y = not (S or Q);
    Q = not (QI or R);
}

// ---- Tables (Modelica.Blocks.Tables) ----------------------------------------------------------

/// Outputs interpolated in a table of one input (MSL Tables.CombiTable1Ds, the table given
/// inline): `table` holds `nrow` rows of `ncol` columns one after the other (the MSL's matrix row
/// by row), `u` in the first, strictly increasing, the value of `y[j]` in column `j + 1`.
/// `smoothness` 1 (LinearSegments) is linear between rows, 3 (ConstantSegments) holds each row up
/// to the next; outside the rows `extrapolation` 1 (HoldLastPoint) holds the end rows, 2
/// (LastTwoPoints) continues the end segments' straight lines. No events (as the MSL's).
component CombiTable1Ds {
    const nrow = 2 "number of rows of the table";
    const ncol = 2 "number of columns of the table: u and ncol - 1 outputs";
    const smoothness = 1 "1: LinearSegments, 3: ConstantSegments";
    const extrapolation = 2 "1: HoldLastPoint, 2: LastTwoPoints";
    param table[nrow*ncol] "the rows (u, value of y[1], ...), one after the other";
    param u_min = table[1] "the least u of the table";
    param u_max = table[(nrow - 1)*ncol + 1] "the largest u of the table";
    var u "input", y[ncol - 1] "outputs";
    assert smoothness == 1 or smoothness == 3
        "smoothness is 1 (LinearSegments) or 3 (ConstantSegments)";
    assert extrapolation == 1 or extrapolation == 2
        "extrapolation is 1 (HoldLastPoint) or 2 (LastTwoPoints)";
    for i in 1:nrow - 1 {
        assert table[i*ncol + 1] > table[(i - 1)*ncol + 1] "the table's first column must increase";
    }
    // row i's u table[(i - 1)*ncol + 1], y[j]'s value table[(i - 1)*ncol + 1 + j]; segment i's
    // share s = (u - u_i)/(u_(i+1) - u_i), clamped to [0, 1] but at the ends with LastTwoPoints
    for j in 1:ncol - 1 {
        y[j] = table[1 + j] + sum(
            (if smoothness == 3 then (if noEvent(u >= table[i*ncol + 1]) then 1 else 0)
             else if extrapolation == 2 and nrow == 2 then
                 (u - table[1])/(table[ncol + 1] - table[1])
             else if extrapolation == 2 and i == 1 then
                 min((u - table[1])/(table[ncol + 1] - table[1]), 1)
             else if extrapolation == 2 and i == nrow - 1 then
                 max((u - table[(i - 1)*ncol + 1])/(table[i*ncol + 1] - table[(i - 1)*ncol + 1]), 0)
             else min(max((u - table[(i - 1)*ncol + 1])
                          /(table[i*ncol + 1] - table[(i - 1)*ncol + 1]), 0), 1))
            *(table[i*ncol + 1 + j] - table[(i - 1)*ncol + 1 + j]) for i in 1:nrow - 1);
    }
}
