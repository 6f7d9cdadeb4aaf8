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

/// The weighted sum of `n` inputs: `y = sum(k[i]*u[i])`.
component Sum {
    const n = 2;
    param k[n] = 1 "weights";
    var u[n] "inputs", y "output";
    y = sum(k[i]*u[i] for i in 1:n);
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
/// `v = k*(e_p + xi + D)`, `y = min(max(v, yMin), yMax)`, the integral
/// `Ti*der(xi) = err + (y - v)/(k*Ni)` (back-calculation: while the output is limited, the
/// integral is pulled back), the derivative `D = Td*s/(1 + s*Td/Nd)` of `wd*u_s - u_m`.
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
    var u_s "setpoint", u_m "measurement", y "output", v "unlimited output",
        err "control error", xi "integral state", xd "derivative filter state", D "derivative part";
    err = u_s - u_m;
    v = k*(wp*u_s - u_m + xi + D);
    y = min(max(v, yMin), yMax);
    Ti*der(xi) = err + (y - v)/(k*Ni);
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
// 1 to 10 (tests/test_blocks.py computes them again and checks every digit).

fn bessel_cr(n) =
    if n == 1 then 1.0023772930076 else
    if n == 3 then 1.324753371005305 else
    if n == 5 then 1.504727116195999 else
    if n == 7 then 1.687152315898449 else
    if n == 9 then 1.859705083528246 else 0;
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
    if n == 10 and i == 5 then 6.025740927311518 else 0;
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
    if n == 10 and i == 5 then 1.734418908564835 else 0;

/// A low-pass filter of order `order` (Modelica's Blocks.Continuous.Filter, low pass,
/// normalized: -3 dB at `f_cut`) of the kind `analogFilter`: 1 critical damping, 2 Bessel,
/// 3 Butterworth, 4 Chebyshev I (pass-band ripple `A_ripple`). As there, real poles come
/// first, each `der(x) = r*(x - input)`, then the conjugate pairs, each two states in their
/// eigenvalue form `der(x1) = a*x1 - b*x2 + ku*input`, `der(x2) = b*x1 + a*x2` with output
/// `x2`; each section feeds the next, and every state starts at rest (steady state).
component Filter {
    const analogFilter = 1 "1: critical damping, 2: Bessel, 3: Butterworth, 4: Chebyshev I";
    const order = 2 "order of the filter";
    const nr = (if analogFilter == 1 then order else (1 - (-1)^order)/2) "real poles";
    const na = (order - nr)/2 "conjugate pole pairs";
    param f_cut = 1 [Hz] "cut-off frequency";
    param gain = 1 "gain at frequency 0";
    param A_ripple = 0.5 "pass-band ripple of the Chebyshev filter, dB";
    param w_cut = 2*pi*f_cut [rad/s] "cut-off angular frequency";
    var u "input", y "output", x[order] "states", uu[nr + na + 1] "input of each section";
    fn chebyshev_eps() = sqrt(10^(A_ripple/10) - 1);
    fn chebyshev_fac() = log(1/chebyshev_eps() + sqrt(1/chebyshev_eps()^2 + 1))/order;
    // the Chebyshev filter is normalized by the frequency where it is -3 dB down, in closed
    // form from the Chebyshev polynomial: cosh(acosh(T)/order)
    fn chebyshev_T() = sqrt(((1 + (1 - nr)*chebyshev_eps()^2)*10^0.3 - 1)/chebyshev_eps()^2);
    fn chebyshev_alpha() = cosh(log(chebyshev_T() + sqrt(chebyshev_T()^2 - 1))/order);
    fn chebyshev_angle(i) = (2*i - 1 + nr)*pi/(2*order);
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
    fn re(i) = -c1(i)*w_cut/2;
    fn im(i) = sqrt(c0(i)*w_cut^2 - re(i)^2);
    assert analogFilter != 2 or order <= 10 "the Bessel filter is tabulated for orders 1 to 10";
    uu[1] = u;
    for i in 1:nr {
        der(x[i]) = -cr()*w_cut*(x[i] - uu[i]);
        uu[i + 1] = x[i];
    }
    for i in 1:na {
        der(x[nr + 2*i - 1]) = re(i)*x[nr + 2*i - 1] - im(i)*x[nr + 2*i]
                               + c0(i)*w_cut^2/im(i)*uu[nr + i];
        der(x[nr + 2*i]) = im(i)*x[nr + 2*i - 1] + re(i)*x[nr + 2*i];
        uu[nr + i + 1] = x[nr + 2*i];
    }
    y = gain*uu[nr + na + 1];
    initial { for i in 1:order { der(x[i]) = 0; } }
}
