/// A cube of 10^3 cells conducting heat: T fixed on x = 0, a flux q into x = L.
component HeatBlock {
    const N = 10;
    param L = 0.1 [m]               "edge of the cube";
    param lambda = 200 [W/(m*K)]    "thermal conductivity (aluminium)";
    param rho_c = 2.4e6 [J/(m^3*K)] "volumetric heat capacity";
    param alpha = lambda/rho_c [m^2/s] "thermal diffusivity";
    param T0 = 293.15 [K]              "the fixed face's and the start's temperature";
    param q = 1e5 [W/m^2]              "heat flux into the face x = L";
    param h = L/N [m];
    param G = lambda*h [W/K]  "conductance between neighbouring cells";
    param C = rho_c*h^3 [J/K] "heat capacity of a cell";
    var T[N*N*N] [K], Qx[(N + 1)*N*N] [W], Qy[N*(N + 1)*N] [W], Qz[N*N*(N + 1)] [W];
    for i in 1:N {
        for j in 1:N {
            for k in 1:N {
                C*der(T[(i - 1)*N*N + (j - 1)*N + k]) = Qx[(i - 1)*N*N + (j - 1)*N + k] - Qx[(i - 1)*N*N + (j - 1)*N + k + N*N] + Qy[(i - 1)*(N + 1)*N + (j - 1)*N + k] - Qy[(i - 1)*(N + 1)*N + (j - 1)*N + k + N]
                    + Qz[(i - 1)*N*(N + 1) + (j - 1)*(N + 1) + k] - Qz[(i - 1)*N*(N + 1) + (j - 1)*(N + 1) + k + 1];
            }
        }
    }
    for i in 2:N {
        for j in 1:N {
            for k in 1:N {
                Qx[(i - 1)*N*N + (j - 1)*N + k] = G*(T[(i - 1)*N*N + (j - 1)*N + k - N*N] - T[(i - 1)*N*N + (j - 1)*N + k]);
            }
        }
    }
    for i in 1:N {
        for j in 2:N {
            for k in 1:N {
                Qy[(i - 1)*(N + 1)*N + (j - 1)*N + k] = G*(T[(i - 1)*N*N + (j - 1)*N + k - N] - T[(i - 1)*N*N + (j - 1)*N + k]);
            }
        }
    }
    for i in 1:N {
        for j in 1:N {
            for k in 2:N {
                Qz[(i - 1)*N*(N + 1) + (j - 1)*(N + 1) + k] = G*(T[(i - 1)*N*N + (j - 1)*N + k - 1] - T[(i - 1)*N*N + (j - 1)*N + k]);
            }
        }
    }
    for j in 1:N {
        for k in 1:N {
            Qx[(j - 1)*N + k] = 2*G*(T0 - T[(j - 1)*N + k]);
            Qx[N*N*N + (j - 1)*N + k] = -q*h^2;
        }
    }
    for i in 1:N {
        for k in 1:N {
            Qy[(i - 1)*(N + 1)*N + k] = 0;
            Qy[(i - 1)*(N + 1)*N + N*N + k] = 0;
        }
    }
    for i in 1:N {
        for j in 1:N {
            Qz[(i - 1)*N*(N + 1) + (j - 1)*(N + 1) + 1] = 0;
            Qz[(i - 1)*N*(N + 1) + (j - 1)*(N + 1) + N + 1] = 0;
        }
    }
    init T = T0;
    simulate {
        stop = L^2/alpha;
        method = bdf;
        output = (L^2/alpha)/10;
        record = (T[1], T[N*N*N]);
    }
}
