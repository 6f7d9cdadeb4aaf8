import rotational;
import thermal;

/// The rotational sources: Position (exact and filtered), Speed, Accelerate, ConstantSpeed,
/// Torque2 and TorqueStep move inertias; the speed-dependent torques and an EddyCurrentTorque
/// (its losses heating a capacitor) are read at a flange turned at a prescribed speed.
component RotationalSources {
    param w = 3 [rad/s] "angular frequency of the exact position";
    rotational.Position exact(exact = true);
    rotational.Inertia i1(J = 1);
    rotational.Position filtered(f_crit = 5);
    rotational.Inertia i2(J = 1);
    rotational.Speed speed(f_crit = 20);
    rotational.Inertia i3(J = 1);
    rotational.Accelerate acc;
    rotational.Inertia i4(J = 1);
    rotational.ConstantSpeed cspeed(w_fixed = 0.7);
    rotational.Torque2 pair;
    rotational.Inertia i5(J = 1);
    rotational.Inertia i6(J = 3);
    rotational.TorqueStep tstep(stepTorque = 4, offsetTorque = 1, startTime = 0.5, useSupport = true);
    rotational.Inertia i7(J = 2);
    rotational.Inertia housing(J = 6);
    rotational.Torque torqueFree(useSupport = false);
    rotational.Inertia i8(J = 4);
    // torques at a flange turned at w = 2*time - 1
    rotational.Speed drive(exact = true);
    rotational.LinearSpeedDependentTorque linear(tau_nominal = 2, w_nominal = 0.5);
    rotational.LinearSpeedDependentTorque linear2(tau_nominal = 2, w_nominal = 0.5, TorqueDirection = false);
    rotational.QuadraticSpeedDependentTorque quad(tau_nominal = 3, w_nominal = 2);
    rotational.QuadraticSpeedDependentTorque quad2(tau_nominal = 3, w_nominal = 2, TorqueDirection = false);
    rotational.SignTorque sgnExp(tau_nominal = 1, w0 = 0.1);
    rotational.SignTorque sgnSine(tau_nominal = 1, w0 = 0.1, reg = 2);
    rotational.SignTorque sgnLin(tau_nominal = 1, w0 = 0.1, reg = 3);
    rotational.SignTorque sgnCos(tau_nominal = 1, w0 = 0.1, reg = 4);
    rotational.EddyCurrentTorque eddy(tau_nominal = 5, w_nominal = 0.4, alpha20 = 0.004, TRef = 300,
                                      useHeatPort = true);
    thermal.HeatCapacitor heat(C = 2);
    rotational.EddyCurrentTorque eddyCold(tau_nominal = 5, w_nominal = 0.4);
    rotational.EddyCurrentTorque eddyInput(tau_nominal = 5, w_nominal = 0.4, useExcitationInput = true);
    rotational.ConstantTorque constant(tau_constant = -1.5);
    connect(exact.flange, i1.flange_a);
    exact.phi_ref = 0.5*sin(w*time);
    connect(filtered.flange, i2.flange_a);
    filtered.phi_ref = (if time < 0.2 then 0 else 1);
    connect(speed.flange, i3.flange_a);
    speed.w_ref = (if time < 0.2 then 0 else 2);
    connect(acc.flange, i4.flange_a);
    acc.a_ref = 3*time;
    connect(pair.flange_a, i5.flange_b);
    connect(pair.flange_b, i6.flange_a);
    pair.tau = -6;
    connect(tstep.flange, i7.flange_a);
    connect(tstep.support, housing.flange_a);
    connect(torqueFree.flange, i8.flange_a);
    torqueFree.tau = 8;
    connect(drive.flange, linear.flange, linear2.flange, quad.flange, quad2.flange,
            sgnExp.flange, sgnSine.flange, sgnLin.flange, sgnCos.flange, eddy.flange,
            eddyCold.flange, eddyInput.flange, constant.flange);
    eddyInput.excitation = 0.5 + time;
    connect(eddy.heatPort, heat.port);
    drive.w_ref = 2*time - 1;
    init i2.w = 0;
    init i5.phi = 0;
    init i5.w = 0;
    init i6.phi = 0;
    init i6.w = 0;
    init i7.phi = 0;
    init i7.w = 0;
    init housing.phi = 0;
    init housing.w = 0;
    init i8.phi = 0;
    init i8.w = 0;
    init heat.T = 300;
    simulate {
        stop = 1; output = 0.01;
        record = (i1.phi, exact.w, i2.phi, filtered.w, i3.phi, i3.w, i4.phi, i4.w, acc.a,
                  cspeed.phi, cspeed.w, i5.phi, i6.phi, i7.w, housing.w, i8.phi, drive.w,
                  linear.tau, linear2.tau, quad.tau, quad2.tau, sgnExp.tau, sgnSine.tau,
                  sgnLin.tau, sgnCos.tau, eddy.tau, eddy.lossPower, eddy.TheatPort, heat.T,
                  eddyCold.tau, eddyInput.tau, constant.tau, constant.w);
    }
}
