// Modelica.Electrical.PowerConverters.DCDC.Control: the control of the DC/DC converters.

package powerconverters.DCDC.Control;

/// A pulse width modulated Boolean firing signal (the MSL's DCDC.Control.SignalPWM, its
/// sawtooth reference): the duty cycle, limited to [0, 1] and sampled at the start of each
/// period `1/f` from `startTime`, is compared with a sawtooth of that period,
/// `fire = dutyCycle > sawtooth`, `notFire = not fire`; so `fire` holds for the duty cycle's
/// share of each period. The comparison is written as `time < tOff`, `tOff` the sample
/// instant plus the sampled duty cycle over `f`. With `useConstantDutyCycle` the input is
/// held at `constantDutyCycle`.
component SignalPWM {
    const Boolean useConstantDutyCycle = true "enables constant duty cycle";
    param constantDutyCycle = 0 [1] "constant duty cycle";
    param f = 1000 [Hz] "switching frequency";
    param startTime = 0 [s] "start time";
    const nConstantDutyCycle = (if useConstantDutyCycle then 1 else 0);
    var dutyCycle [1] "duty cycle (the input)";
    discrete dutyCycleSampled = 0 [1] "the limited duty cycle, held for a period";
    discrete tOff = startTime [s] "where the sawtooth reaches the sampled duty cycle";
    discrete Boolean fire [1] "firing PWM signal", notFire [1] "inverted firing signal";
    for k in 1:nConstantDutyCycle { dutyCycle = constantDutyCycle; }
    when sample(startTime, 1/f) {
        dutyCycleSampled := min(max(dutyCycle, 0), 1);
        tOff := time + min(max(dutyCycle, 0), 1)/f;
    }
    fire = time < tOff;
    notFire = not fire;
}

/// A voltage mapped linearly to a duty cycle (the MSL's DCDC.Control.Voltage2DutyCycle):
/// `max(min(v, vLim), 0)/vLim`, or with `useBipolarVoltage` (the default)
/// `(max(min(v, vLim), -vLim)/vLim + 1)/2`, or with `reciprocal` `1 - vLim/max(v, vLim)`; the
/// limit `vLim` is the input, or with `useConstantVoltageLimit` (the default) held at `VLim`.
component Voltage2DutyCycle {
    const Boolean reciprocal = false "enables the reciprocal formula";
    const Boolean useBipolarVoltage = true "enables a bipolar input voltage range";
    const Boolean useConstantVoltageLimit = true "enables a constant voltage limit";
    param VLim [V] "voltage range limit mapped to dutyCycle = 1 resp. 0";
    const nConstantVoltageLimit = (if useConstantVoltageLimit then 1 else 0);
    var v [V] "voltage (the input)", vLim [V] "voltage limit (the input)",
        dutyCycle [1] "duty cycle (the output)";
    for k in 1:nConstantVoltageLimit { vLim = VLim; }
    dutyCycle = (if not reciprocal then
                     (if not useBipolarVoltage then max(min(v, vLim), 0)/vLim
                      else (max(min(v, vLim), -vLim)/vLim + 1)/2)
                 else 1 - vLim/max(v, vLim));
}
