// Hydraulic fluid.

package hydraulics;

/// HLP32 mineral oil at a constant 40 degC (the constants of the authors' CoCoViLa fluid model):
/// density and kinematic viscosity as functions of the gauge pressure `p`.
component Oil {
    param rho0 = 870/(1 + 8e-4*25) [kg/m^3] "density at zero gauge pressure";
    param Af = 12                          "compressibility coefficient of the density law";
    param Bf = 16.4e8 [Pa]                 "pressure coefficient of the density law";
    param nue0 = 32e-6 [m^2/s]             "kinematic viscosity at zero gauge pressure";
    param knue = 3e-8 [Pa^-1]              "pressure coefficient of the viscosity";
    var p [Pa]        "gauge pressure",
        rho [kg/m^3]  "density",
        nue [m^2/s]   "kinematic viscosity";

    rho = rho0*(1 + p/(Af*p + Bf));
    nue = nue0*(1 + knue*p);
}
