import blocks;

/// The math blocks on chosen inputs (tests/test_library_blocks.py), and the mean over a period
/// of a sine, of a rectified sine and of a negative signal clipped at 0.
component MathBlocks {
    param f = 2 [Hz] "the frequency of the sines";
    var s "a sine", c "a cosine (the sign's input: none of its zeros at the start)";
    s = sin(2*pi*f*time);
    c = cos(2*pi*f*time);
    blocks.Feedback feedback;
    blocks.Add3 add3(k1 = 2, k2 = -1, k3 = 0.5);
    blocks.Product product;
    blocks.Division division;
    blocks.Abs abs1;
    blocks.Abs absEvents(generateEvent = true);
    blocks.Sign sign1;
    blocks.Sign signEvents(generateEvent = true);
    blocks.Sqrt sqrt1;
    blocks.Max max1;
    blocks.Min min1;
    blocks.Mean mean(f = f, y0 = -1);
    blocks.Mean meanAbs(f = f);
    blocks.Mean meanClipped(f = f, yGreaterOrEqualZero = true, y0 = 3);
    feedback.u1 = 2*time;
    feedback.u2 = s;
    add3.u1 = time;
    add3.u2 = s;
    add3.u3 = 4;
    product.u1 = time;
    product.u2 = s;
    division.u1 = s;
    division.u2 = 1 + time;
    abs1.u = s;
    absEvents.u = s;
    sign1.u = c;
    signEvents.u = c;
    sqrt1.u = 1 + s;
    max1.u1 = s;
    max1.u2 = 0.5 - time;
    min1.u1 = s;
    min1.u2 = 0.5 - time;
    mean.u = 1 + 3*s;
    meanAbs.u = abs1.y;
    meanClipped.u = -1 + s;
    simulate {
        stop = 2; output = 0.001; rtol = 1e-8; atol = 1e-10;
        record = (s, c, feedback.y, add3.y, product.y, division.y, abs1.y, absEvents.y, sign1.y,
                  signEvents.y, sqrt1.y, max1.y, min1.y, mean.y, meanAbs.y, meanClipped.y);
    }
}
