import electrical;

/// Coupled inductors and transformers: a transformer (L1 = 1 H, L2 = 0.25 H, M = 0.45 H) on a
/// 1 V step with its secondary shorted through 1 Ohm, another on a sine with the secondary
/// open (v2 = M/L1*v1); an ideal transformer of ratio 10 feeding 2 Ohm, and one with a
/// magnetizing inductance; a saturating inductor on 10 V, past its nominal current.
component Transformers {
    electrical.StepVoltage step(V = 1);
    electrical.SineVoltage sine(V = 100, f = 50);
    electrical.ConstantVoltage ten(V = 10);
    electrical.Transformer shorted(L1 = 1, L2 = 0.25, M = 0.45);
    electrical.Transformer open(L1 = 1, L2 = 0.25, M = 0.45);
    electrical.IdealTransformer ideal(n = 10);
    electrical.IdealTransformer magnetized(n = 10, considerMagnetization = true, Lm1 = 2);
    electrical.SaturatingInductor saturating;
    electrical.Resistor r1(R = 1);
    electrical.Resistor r2(R = 2);
    electrical.Resistor r3(R = 2);
    electrical.Ground g1;
    electrical.Ground g2;
    electrical.Ground g3;
    electrical.Ground g4;
    connect(step.p, shorted.p1);
    connect(ten.p, saturating.p);
    connect(shorted.p2, r1.p);
    connect(sine.p, open.p1, ideal.p1, magnetized.p1);
    connect(ideal.p2, r2.p);
    connect(magnetized.p2, r3.p);
    connect(g1.p, step.n, ten.n, sine.n, shorted.n1, open.n1, ideal.n1, magnetized.n1, saturating.n);
    connect(g2.p, shorted.n2, r1.n);
    connect(g3.p, ideal.n2, r2.n);
    connect(g4.p, magnetized.n2, r3.n, open.n2);
    init shorted.i1 = 0;
    init shorted.i2 = 0;
    init open.i1 = 0;
    init magnetized.im1 = 0;
    init saturating.i = 0;
    simulate {
        stop = 0.2;
        output = 1e-4;
        rtol = 1e-8;
        record = (shorted.i1, shorted.i2, open.v1, open.v2, ideal.v1, ideal.v2, ideal.i1, ideal.i2,
                  magnetized.i1, magnetized.i2, magnetized.im1, saturating.i, saturating.Psi,
                  saturating.Lact, saturating.Ipar);
    }
}
