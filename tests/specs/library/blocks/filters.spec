import blocks;

/// The filters' gains, each from the amplitude of its settled response to a sine
/// (tests/test_library_blocks.py): -3 dB at the cut-off of LowpassButterworth (orders 1 to 3),
/// CriticalDamping and the high pass, band pass and band stop of Filter, and their gains in the
/// pass and stop bands.
component Filters {
    param f = 4 [Hz] "the cut-off frequency, and the band's centre";
    param fLow = 2 [Hz] "the lower band frequency";
    param fHigh = 8 [Hz] "the upper band frequency";
    param fLow2 = 3 [Hz] "the lower frequency of a narrower band about f";
    param fHigh2 = 16/3 [Hz] "its upper frequency";
    blocks.LowpassButterworth bw1(n = 1, f = f);
    blocks.LowpassButterworth bw2(n = 2, f = f);
    blocks.LowpassButterworth bw3(n = 3, f = f);
    blocks.LowpassButterworth bwDC(n = 3, f = f);
    blocks.CriticalDamping cd(n = 3, f = f);
    blocks.CriticalDamping cdRaw(n = 2, f = f, normalized = false);
    blocks.Filter hp(analogFilter = 3, filterType = 2, order = 3, f_cut = f);
    blocks.Filter hpHF(analogFilter = 3, filterType = 2, order = 3, f_cut = f);
    blocks.Filter hpDC(analogFilter = 1, filterType = 2, order = 2, f_cut = f);
    blocks.Filter bpLow(analogFilter = 3, filterType = 3, order = 2, f_min = fLow, f_cut = fHigh);
    blocks.Filter bpMid(analogFilter = 3, filterType = 3, order = 2, f_min = fLow, f_cut = fHigh);
    blocks.Filter bpHigh(analogFilter = 3, filterType = 3, order = 2, f_min = fLow, f_cut = fHigh);
    blocks.Filter bpCDLow(analogFilter = 1, filterType = 3, order = 2, f_min = fLow2,
                          f_cut = fHigh2, gain = 2);
    blocks.Filter bpCDMid(analogFilter = 1, filterType = 3, order = 2, f_min = fLow2,
                          f_cut = fHigh2, gain = 2);
    blocks.Filter bsLow(analogFilter = 3, filterType = 4, order = 3, f_min = fLow, f_cut = fHigh);
    blocks.Filter bsMid(analogFilter = 3, filterType = 4, order = 3, f_min = fLow, f_cut = fHigh);
    blocks.Filter bsDC(analogFilter = 3, filterType = 4, order = 3, f_min = fLow, f_cut = fHigh);
    blocks.Filter bsCheb(analogFilter = 4, filterType = 4, order = 2, f_min = fLow, f_cut = fHigh);
    var atF "sin(2 pi f t)", atLow "sin(2 pi fLow t)", atHigh "sin(2 pi fHigh t)";
    atF = sin(2*pi*f*time);
    atLow = sin(2*pi*fLow*time);
    atHigh = sin(2*pi*fHigh*time);
    bw1.u = atF;
    bw2.u = atF;
    bw3.u = atF;
    bwDC.u = 0.5;
    cd.u = atF;
    cdRaw.u = atF;
    hp.u = atF;
    hpHF.u = sin(20*pi*f*time);
    hpDC.u = 0.5;
    bpLow.u = atLow;
    bpMid.u = atF;
    bpHigh.u = atHigh;
    bpCDLow.u = sin(2*pi*fLow2*time);
    bpCDMid.u = atF;
    bsLow.u = atLow;
    bsMid.u = atF;
    bsDC.u = 0.5;
    bsCheb.u = atHigh;
    simulate {
        stop = 4; output = 0.001; rtol = 1e-8; atol = 1e-12;
        record = (bw1.y, bw2.y, bw3.y, bwDC.y, cd.y, cdRaw.y, hp.y, hpHF.y, hpDC.y, bpLow.y,
                  bpMid.y, bpHigh.y, bpCDLow.y, bpCDMid.y, bsLow.y, bsMid.y, bsDC.y, bsCheb.y);
    }
}
