// Modelica.Electrical.PowerConverters.ACDC: AC/DC converters (rectifiers) of ideal
// semiconductors. `vAC = ac_p.v - ac_n.v`, `iAC` into ac_p; `vDC = dc_p.v - dc_n.v`, `iDC`
// into dc_p (negative where the rectifier delivers current).

package powerconverters.ACDC;

import electrical;

/// A two-pulse Graetz diode bridge (the MSL's ACDC.DiodeBridge2Pulse): `diode_p1` from ac_p and
/// `diode_p2` from ac_n to dc_p, `diode_n1` from dc_n to ac_p and `diode_n2` from dc_n to
/// ac_n, so that `vDC` is `abs(vAC)` less the diodes' drops; the optional heat port of the
/// diodes.
component DiodeBridge2Pulse {
    param RonDiode = 1e-05 [Ohm] "closed diode resistance";
    param GoffDiode = 1e-05 [S] "opened diode conductance";
    param VkneeDiode = 0 [V] "diode forward threshold voltage";
    const Boolean useHeatPort = false "= true, if heatPort is enabled";
    param T = 293.15 [K] "fixed device temperature if useHeatPort = false";
    const nHeat = (if useHeatPort then 1 else 0);
    var v_acp [V], i_acp [A], v_acn [V], i_acn [A], v_dcp [V], i_dcp [A], v_dcn [V], i_dcn [A],
        vAC [V] "AC voltage", iAC [A] "AC current", powerAC [W] "AC power",
        vDC [V] "DC voltage", iDC [A] "DC current", powerDC [W] "DC power",
        LossPower [W] "loss power of the diodes", heatPort_T [K], heatPort_Q_flow [W];
    pole ac_p = (v_acp, flow i_acp) at left;
    pole ac_n = (v_acn, flow i_acn) at left;
    pole dc_p = (v_dcp, flow i_dcp) at right;
    pole dc_n = (v_dcn, flow i_dcn) at right;
    pole heatPort = (heatPort_T, flow heatPort_Q_flow) at bottom;
    electrical.IdealDiode diode_p1(useHeatPort = useHeatPort, T = T, Ron = RonDiode,
                                   Goff = GoffDiode, Vknee = VkneeDiode);
    electrical.IdealDiode diode_p2(useHeatPort = useHeatPort, T = T, Ron = RonDiode,
                                   Goff = GoffDiode, Vknee = VkneeDiode);
    electrical.IdealDiode diode_n1(useHeatPort = useHeatPort, T = T, Ron = RonDiode,
                                   Goff = GoffDiode, Vknee = VkneeDiode);
    electrical.IdealDiode diode_n2(useHeatPort = useHeatPort, T = T, Ron = RonDiode,
                                   Goff = GoffDiode, Vknee = VkneeDiode);
    vAC = v_acp - v_acn;
    iAC = i_acp;
    powerAC = vAC*iAC;
    vDC = v_dcp - v_dcn;
    iDC = i_dcp;
    powerDC = vDC*iDC;
    LossPower = diode_p1.LossPower + diode_p2.LossPower + diode_n1.LossPower
                + diode_n2.LossPower;
    connect(diode_p2.n, diode_p1.n, dc_p);
    connect(diode_n1.p, diode_n2.p, dc_n);
    connect(ac_p, diode_p1.p, diode_n1.n);
    connect(ac_n, diode_p2.p, diode_n2.n);
    for k in 1:nHeat {
        connect(diode_p1.heatPort, heatPort);
        connect(diode_p2.heatPort, heatPort);
        connect(diode_n1.heatPort, heatPort);
        connect(diode_n2.heatPort, heatPort);
    }
    for k in 1:1 - nHeat { heatPort_T = T; }
}
