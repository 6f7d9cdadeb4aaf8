import blocks;

/// CombiTable1Ds on an input that sweeps -1 .. 3.5 (tests/test_library_blocks.py): two
/// outputs linear between the rows, continued by the end segments' lines (LastTwoPoints) or
/// held (HoldLastPoint), constant segments, and a table of two rows. The sweep starts a
/// quarter of an output interval off the rows, so that no sample falls on a jump of the
/// constant segments (no events there, as in the MSL).
component Tables {
    param rate = 1 [1/s] "the input's slope";
    var x "the input, a state", uMax "the table's largest input";
    init x = -0.99975;
    der(x) = rate;
    blocks.CombiTable1Ds tab(nrow = 4, ncol = 3,
                             table = [0, 0, 1,  1, 2, 1,  1.5, 1, 0,  2.5, 3, -1]);
    blocks.CombiTable1Ds hold(nrow = 4, table = [0, 0,  1, 2,  1.5, 1,  2.5, 3], extrapolation = 1);
    blocks.CombiTable1Ds stairs(nrow = 4, table = [0, 0,  1, 2,  1.5, 1,  2.5, 3], smoothness = 3);
    blocks.CombiTable1Ds line(table = [1, 2,  3, -2]);
    tab.u = x;
    hold.u = x;
    stairs.u = x;
    line.u = x;
    uMax = tab.u_max;
    simulate {
        stop = 4.5; output = 0.001;
        record = (x, tab.y, hold.y, stairs.y, line.y, uMax);
    }
}
