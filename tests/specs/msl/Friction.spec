import rotational;

/// Modelica.Blocks.Sources.Constant: `y = k`.
component Constant {
    param k = 1 "constant output value";
    var y "output";
    y = k;
}

/// Modelica.Blocks.Sources.Step: `offset` before `startTime`, `offset + height` from then on.
component Step {
    param height = 1 "height of the step";
    param offset = 0 "offset of the output";
    param startTime = 0 [s] "output = offset for time < startTime";
    var y "output";
    y = offset + (if time < startTime then 0 else height);
}

/// Modelica.Blocks.Sources.Sine: `offset + amplitude*sin(2*pi*f*(time - startTime) + phase)`
/// from `startTime`, `offset` before.
component Sine {
    param amplitude = 1 "amplitude of the sine wave";
    param f = 1 [Hz] "frequency of the sine wave";
    param phase = 0 [rad] "phase of the sine wave";
    param offset = 0 "offset of the output";
    param startTime = 0 [s] "output = offset for time < startTime";
    var y "output";
    y = offset + (if time < startTime then 0 else amplitude*sin(2*pi*f*(time - startTime) + phase));
}

/// Modelica.Blocks.Math.Product: `y = u1*u2`.
component Product {
    var u1 "first input", u2 "second input", y "output";
    y = u1*u2;
}

/// Modelica.Mechanics.Rotational.Interfaces.PartialFriction: Coulomb friction with stiction,
/// the MSL's state machine of `mode` (-1 backward sliding, 0 stuck, 1 forward sliding,
/// 2 free, 3 unknown at the start) and the flags `startForward`, `startBackward` (1 true,
/// 0 false) with the path parameter `sa` of the characteristic: locked, `a_relfric = 0` and
/// the torque `sa`; sliding, `a_relfric = sa -+ tau0_max`.
///
/// The MSL defines the flags and the mode by equations on `pre(mode)` and
/// `pre(startForward)`; here they are discrete variables changed by `when`s, one for each
/// way the MSL's equations change them: between events `pre(mode)` is `mode`, and each
/// `when` fires where the MSL's equation turns to its new value. The `when`s test the mode
/// tolerantly (`abs(mode) < 0.5` for `mode == Stuck`). `initial()` (the flags' and the mode's
/// values at the start) is the first instant of `sample(t_start, ...)`, the run's start time.
component PartialFriction {
    param w_small = 1.0e10 [rad/s] "relative angular velocity near to zero if jumps due to a reinit(..) of the velocity can occur";
    param t_start = 0 [s] "start time of the run (the instant of the MSL's initial())";
    const Unknown = 3 "value of mode is not known";
    const Free = 2 "element is not active";
    const Forward = 1 "w_relfric > 0 (forward sliding)";
    const Stuck = 0 "w_relfric = 0 (forward sliding, locked or backward sliding)";
    const Backward = -1 "w_relfric < 0 (backward sliding)";
    const unitAngularAcceleration = 1 [rad/s^2];
    const unitTorque = 1 [N*m];
    var w_relfric [rad/s] "relative angular velocity between frictional surfaces",
        a_relfric [rad/s^2] "relative angular acceleration between frictional surfaces",
        tau0 [N*m] "friction torque for w_relfric = 0 and forward sliding",
        tau0_max [N*m] "maximum friction torque for w_relfric = 0 and locked",
        free [1] "1 (true): the frictional element is not active",
        sa [1] "path parameter of the friction characteristic tau = f(a_relfric)",
        locked [1] "1 (true): w_rel = 0 and not sliding";
    discrete mode = Unknown "mode of friction (-1 backward sliding, 0 stuck, 1 forward sliding, 2 inactive, 3 unknown)";
    discrete startForward = 0 "1 (true): w_relfric = 0 and start of forward sliding";
    discrete startBackward = 0 "1 (true): w_relfric = 0 and start of backward sliding";

    locked = (if free < 0.5 and not (abs(mode - Forward) < 0.5 or startForward > 0.5
                                     or abs(mode - Backward) < 0.5 or startBackward > 0.5)
              then 1 else 0);
    a_relfric/unitAngularAcceleration =
        (if locked > 0.5 then 0
         else if free > 0.5 then sa
         else if startForward > 0.5 then sa - tau0_max/unitTorque
         else if startBackward > 0.5 then sa + tau0_max/unitTorque
         else if abs(mode - Forward) < 0.5 then sa - tau0_max/unitTorque
         else sa + tau0_max/unitTorque);

    // initial(): pre(mode) = Unknown, startForward = (w_relfric > 0), startBackward =
    // (w_relfric < 0), so the mode starts as the sign of w_relfric, or Free; the flags are
    // false again right after the start (pre(mode) is no longer Stuck).
    when sample(t_start, 1e300) {
        mode := (if free > 0.5 then Free
                 else if w_relfric > 0 then Forward
                 else if w_relfric < 0 then Backward else Stuck);
    }
    // free turns true: mode = Free, and the flags (pre(mode) == Stuck no longer) false
    when free > 0.5 { mode := Free; startForward := 0; startBackward := 0; }
    // free turns false (pre(mode) == Free): sliding the way w_relfric goes, else stuck
    when abs(mode - Free) < 0.5 and free < 0.5 {
        mode := (if w_relfric > 0 then Forward else if w_relfric < 0 then Backward else Stuck);
    }
    // sliding forward until w_relfric > 0 turns false: stuck (or backward after a jump)
    when abs(mode - Forward) < 0.5 and w_relfric <= 0 {
        mode := (if w_relfric < -w_small then Backward else Stuck);
    }
    when abs(mode - Backward) < 0.5 and w_relfric >= 0 {
        mode := (if w_relfric > w_small then Forward else Stuck);
    }
    // stuck: start sliding where sa exceeds tau0_max, give up where it falls to tau0
    when abs(mode) < 0.5 and startForward < 0.5 and sa > tau0_max/unitTorque {
        startForward := 1;
    }
    when abs(mode) < 0.5 and startBackward < 0.5 and sa < -tau0_max/unitTorque {
        startBackward := 1;
    }
    when abs(mode) < 0.5 and startForward > 0.5 and sa <= tau0/unitTorque {
        startForward := 0;
    }
    when abs(mode) < 0.5 and startBackward > 0.5 and sa >= -tau0/unitTorque {
        startBackward := 0;
    }
    // started and moving: sliding (pre(mode) no longer Stuck ends the flag)
    when abs(mode) < 0.5 and startForward > 0.5 and w_relfric > 0 {
        mode := Forward;
        startForward := 0;
    }
    when abs(mode) < 0.5 and startBackward > 0.5 and w_relfric < 0 {
        mode := Backward;
        startBackward := 0;
    }
}

/// Modelica.Mechanics.Rotational.Components.Clutch: a compliant element with relative states
/// (PartialCompliantWithRelativeStates, `phi_rel` and `w_rel` preferred) and Coulomb friction
/// pressed by `f_n = fn_max*f_normalized`, engaged while `f_n > 0`. The friction coefficient is
/// the table `mu_pos` (`mu_w`, `mu_mu`: w_rel >= 0 and mu), interpolated linearly (held beyond
/// its ends: the MSL's Vectors.interpolate extrapolates, which for a one-row table, as here,
/// is the same).
component Clutch extends PartialFriction {
    const nmu = 1 "rows of the table mu_pos";
    param mu_w[nmu] = [0] [rad/s] "mu_pos[:, 1]: w_rel";
    param mu_mu[nmu] = [0.5] "mu_pos[:, 2]: positive sliding friction coefficient";
    param peak = 1 "peak for maximum value of mu at w == 0 (mu0_max = peak*mu_pos[1,2])";
    param cgeo = 1 "geometry constant containing friction distribution assumption";
    param fn_max = 1 [N] "maximum normal force";
    var phi_rel [rad] "relative rotation angle (flange_b.phi - flange_a.phi)",
        w_rel [rad/s] "relative angular velocity", a_rel [rad/s^2] "relative angular acceleration",
        tau [N*m] "torque between flanges (= flange_b.tau)",
        phi_a [rad], tau_a [N*m], phi_b [rad], tau_b [N*m],
        mu0 [1] "friction coefficient for w = 0 and forward sliding",
        f_n [N] "normal force, the MSL's fn (`fn` is a keyword here): fn_max*f_normalized",
        f_normalized [1] "normalized force signal 0..1 (the input)";
    pole flange_a = (phi_a, flow tau_a);
    pole flange_b = (phi_b, flow tau_b);
    state phi_rel, w_rel;
    fn mu(w) = interp(w, mu_w, mu_mu);
    phi_rel = phi_b - phi_a;
    w_rel = der(phi_rel);
    a_rel = der(w_rel);
    tau_b = tau;
    tau_a = -tau;
    mu0 = mu(0);
    w_relfric = w_rel;
    a_relfric = a_rel;
    f_n = fn_max*f_normalized;
    free = (if f_n <= 0 then 1 else 0);
    tau0 = mu0*cgeo*f_n;
    tau0_max = peak*tau0;
    tau = (if locked > 0.5 then sa*unitTorque
           else if free > 0.5 then 0
           else cgeo*f_n*(if startForward > 0.5 then mu(w_rel)
                         else if startBackward > 0.5 then -mu(w_rel)
                         else if abs(mode - Forward) < 0.5 then mu(w_rel)
                         else -mu(-w_rel)));
}

/// Modelica.Mechanics.Rotational.Components.Brake: Coulomb friction between the flanges
/// (rigidly joined) and the support, pressed by `f_n = fn_max*f_normalized`, active while
/// `f_n > 0`; the friction table as in Clutch.
component Brake extends PartialFriction {
    const nmu = 1 "rows of the table mu_pos";
    param mu_w[nmu] = [0] [rad/s] "mu_pos[:, 1]: w";
    param mu_mu[nmu] = [0.5] "mu_pos[:, 2]: positive sliding friction coefficient";
    param peak = 1 "peak for maximum value of mu at w == 0 (mu0_max = peak*mu_pos[1,2])";
    param cgeo = 1 "geometry constant containing friction distribution assumption";
    param fn_max = 1 [N] "maximum normal force";
    var phi [rad] "angle between the shaft flanges and the support",
        tau [N*m] "brake friction torque",
        w [rad/s] "absolute angular velocity of flange_a and flange_b",
        a [rad/s^2] "absolute angular acceleration of flange_a and flange_b",
        phi_a [rad], tau_a [N*m], phi_b [rad], tau_b [N*m],
        phi_support [rad] "angle of the support", tau_support [N*m],
        mu0 [1] "friction coefficient for w = 0 and forward sliding",
        f_n [N] "normal force, the MSL's fn (`fn` is a keyword here): fn_max*f_normalized",
        f_normalized [1] "normalized force signal 0..1 (the input)";
    pole flange_a = (phi_a, flow tau_a);
    pole flange_b = (phi_b, flow tau_b);
    pole support = (phi_support, flow tau_support);
    fn mu(x) = interp(x, mu_w, mu_mu);
    tau_support = -tau_a - tau_b;
    mu0 = mu(0);
    phi = phi_a - phi_support;
    phi_b = phi_a;
    w = der(phi);
    a = der(w);
    w_relfric = w;
    a_relfric = a;
    tau_a + tau_b - tau = 0;
    f_n = fn_max*f_normalized;
    tau0 = mu0*cgeo*f_n;
    tau0_max = peak*tau0;
    free = (if f_n <= 0 then 1 else 0);
    tau = (if locked > 0.5 then sa*unitTorque
           else if free > 0.5 then 0
           else cgeo*f_n*(if startForward > 0.5 then mu(w)
                         else if startBackward > 0.5 then -mu(-w)
                         else if abs(mode - Forward) < 0.5 then mu(w)
                         else -mu(-w)));
}

/// Modelica.Mechanics.Rotational.Examples.Friction: a drive train with a clutch and a brake;
/// a motor torque of 200*sin(100 t) N*m acts until `startTime`, when the brake engages.
component Friction {
    param startTime = 0.5 [s] "start time of step";
    var tMotor [N*m] "driving torque of inertia3", tClutch [N*m] "friction torque of clutch",
        tBrake [N*m] "friction torque of brake", tSpring [N*m] "spring torque";
    rotational.Torque torque;
    rotational.Inertia inertia3(J = 1);
    Clutch clutch(fn_max = 160);
    rotational.Inertia inertia2(J = 0.05);
    rotational.SpringDamper spring(c = 160, d = 1);
    rotational.Inertia inertia1(J = 1);
    Brake brake(fn_max = 1600);
    Constant const1(k = 1);
    Step step(startTime = startTime);
    Step step2(height = -1, offset = 1, startTime = startTime);
    Sine sine(amplitude = 200, f = 50/pi);
    Product product;
    rotational.Fixed fixed;
    tMotor = torque.tau;
    tClutch = clutch.tau;
    tBrake = brake.tau;
    tSpring = spring.tau;
    connect(torque.flange, inertia3.flange_a);
    connect(inertia3.flange_b, clutch.flange_a);
    connect(clutch.flange_b, inertia2.flange_a);
    connect(inertia2.flange_b, spring.flange_a);
    connect(spring.flange_b, brake.flange_a);
    connect(brake.flange_b, inertia1.flange_a);
    product.u1 = sine.y;
    product.u2 = step2.y;
    torque.tau = product.y;
    clutch.f_normalized = const1.y;
    brake.f_normalized = step.y;
    connect(torque.support, fixed.flange);
    connect(brake.support, fixed.flange);
    init inertia3.phi = 0;
    init inertia3.w = 100;
    init inertia2.phi = 0;
    init inertia2.w = 90;
    init inertia1.phi = 0;
    init inertia1.w = 90;
    simulate {
        start = 0;
        stop = 3;
        output = 0.001;
        rtol = 1e-6;
        record = (tMotor, tClutch, tBrake, tSpring, inertia1.w, inertia2.w, inertia3.w,
                  clutch.mode, brake.mode);
    }
}
