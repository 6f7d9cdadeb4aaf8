import blocks;

/// Modelica.Blocks.Sources.Step: `offset` before `startTime`, `offset + height` from then on.
component Step {
    param height = 1 "height of the step";
    param offset = 0 "offset of the output";
    param startTime = 0 [s] "output = offset for time < startTime";
    var y "output";
    y = offset + (if time < startTime then 0 else height);
}

/// Modelica.Blocks.Continuous.Der: the derivative of the input, `y = der(u)`.
component Der {
    var u "input", y "output";
    y = der(u);
}

/// Modelica.Blocks.Nonlinear.SlewRateLimiter: the output follows the input with
/// `der(y) = (u - y)/Td`, that rate limited to `[Falling, Rising]`. `initType` as
/// Modelica.Blocks.Types.Init: 2 SteadyState (`y = u` at the start), 3 InitialState and
/// 4 InitialOutput (`y = y_start`); 1 NoInit (`y` from nothing but its start value) is
/// written as InitialOutput, since a state without an equation starts at its `init` here.
/// `strict = 1` evaluates the limits with `noEvent`, as the MSL's `strict = true`.
component SlewRateLimiter {
    param Rising = 1 "maximum rising slew rate [+small..+inf) [1/s]";
    param Falling = -Rising "maximum falling slew rate (-inf..-small] [1/s]";
    param Td = 0.001 [s] "derivative time constant";
    const initType = 2 "1 NoInit, 2 SteadyState, 3 InitialState, 4 InitialOutput";
    param y_start = 0 "initial or guess value of the output (the state)";
    const strict = 0 "1: strict limits with noEvent";
    var u "input", y "output", val "unlimited rate (u - y)/Td";
    val = (u - y)/Td;
    der(y) = (if strict == 1 then
                  (if noEvent(val < Falling) then Falling
                   else if noEvent(val > Rising) then Rising else val)
              else (if val < Falling then Falling else if val > Rising then Rising else val));
    initial { y = (if initType == 2 then u else y_start); }
}

/// Modelica.Blocks.Examples.SlewRateLimiter: a position step smoothed by limiting its
/// velocity to vMax (slew rate limiter on the position) and its acceleration to 20 (on the
/// velocity, the derivative of the limited position), then integrated back to a position.
component SlewRateLimiter_Example {
    param vMax = 2 [m/s] "max. velocity";
    param aMax = 20 [m/s^2] "max. acceleration";
    var s [m] "reference position", sSmoothed [m] "smoothed position",
        vLimited [m/s] "limited velocity", aLimited [m/s^2] "limited acceleration";
    Step positionStep(startTime = 0.1);
    SlewRateLimiter limit_v(initType = 4, Rising = vMax, y_start = positionStep.offset,
                            Td = 0.0001);
    Der v;
    SlewRateLimiter limit_a(initType = 4, y_start = 0, Rising = 20, Td = 0.0001);
    blocks.Integrator positionSmoothed(k = 1, y_start = positionStep.offset);
    Der a;
    s = positionStep.y;
    sSmoothed = positionSmoothed.y;
    vLimited = limit_a.y;
    aLimited = a.y;
    limit_v.u = positionStep.y;
    v.u = limit_v.y;
    limit_a.u = v.y;
    positionSmoothed.u = limit_a.y;
    a.u = limit_a.y;
    simulate {
        start = 0;
        stop = 1;
        output = 0.001;
        rtol = 1e-6;
        record = (s, sSmoothed, vLimited, aLimited);
    }
}
