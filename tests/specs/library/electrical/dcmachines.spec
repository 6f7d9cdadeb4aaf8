import electrical;
import rotational;
import thermal;
import machines;

/// The three DC machines on their nominal armature voltage of 100 V: the permanent magnet
/// machine and the separately excited one (1 A excitation from 100 V, a fifth of its
/// inductance stray) run free until 0.75 s, then carry their nominal torque; the series
/// excited machine carries its nominal torque from the start; a permanent magnet machine and a
/// series excited one are locked, their windings' heat ports at 353.15 K.
component DCMachines {
    param tauNominalPM = 100*95/(1425*2*pi/60) [N*m] "nominal torque, psi*IaNominal";
    param tauNominalSE = 100*94/(1410*2*pi/60) [N*m] "nominal torque, ViNominal*IaNominal/wNominal";
    electrical.ConstantVoltage va(V = 100);
    electrical.ConstantVoltage ve(V = 100);
    electrical.Ground ga;
    electrical.Ground ge;
    machines.DC_PermanentMagnet pm;
    rotational.TorqueStep loadPM(stepTorque = -tauNominalPM, startTime = 0.75);
    machines.DC_ElectricalExcited ee(sigmae = 0.2);
    rotational.TorqueStep loadEE(stepTorque = -tauNominalPM, startTime = 0.75);
    machines.DC_SeriesExcited se;
    rotational.TorqueStep loadSE(stepTorque = -tauNominalSE);
    machines.DC_PermanentMagnet pmLocked(useThermalPort = true, alpha20a = 0.004);
    rotational.Fixed lockPM;
    machines.DC_SeriesExcited seLocked(useThermalPort = true, alpha20a = 0.004, alpha20e = 0.004);
    rotational.Fixed lockSE;
    thermal.FixedTemperature hot(T = 353.15);
    connect(va.p, pm.pin_ap, ee.pin_ap, se.pin_ap, pmLocked.pin_ap, seLocked.pin_ap);
    connect(se.pin_an, se.pin_ep);
    connect(seLocked.pin_an, seLocked.pin_ep);
    connect(ga.p, va.n, pm.pin_an, ee.pin_an, se.pin_en, pmLocked.pin_an, seLocked.pin_en);
    connect(ve.p, ee.pin_ep);
    connect(ge.p, ve.n, ee.pin_en);
    connect(pm.flange, loadPM.flange);
    connect(ee.flange, loadEE.flange);
    connect(se.flange, loadSE.flange);
    connect(pmLocked.flange, lockPM.flange);
    connect(seLocked.flange, lockSE.flange);
    connect(hot.port, pmLocked.heatPortArmature, seLocked.heatPortArmature,
            seLocked.heatPortSeriesExcitation);
    init pm.la.i = 0;
    init pm.inertiaRotor.phi = 0;
    init pm.inertiaRotor.w = 0;
    init ee.la.i = 0;
    init ee.airGapDC.ie = 0;
    init ee.inertiaRotor.phi = 0;
    init ee.inertiaRotor.w = 0;
    init se.la.i = 0;
    init se.inertiaRotor.phi = 0;
    init se.inertiaRotor.w = 0;
    init pmLocked.la.i = 0;
    init seLocked.la.i = 0;
    simulate {
        stop = 1.5;
        output = 1e-3;
        record = (pm.wMechanical, pm.ia, pm.tauElectrical, ee.wMechanical, ee.ia, ee.ie,
                  se.wMechanical, se.ia, se.tauElectrical, pmLocked.ia, pmLocked.tauElectrical,
                  pmLocked.Qa, seLocked.ia, seLocked.tauElectrical, seLocked.Qa, seLocked.Qse,
                  hot.Q);
    }
}
