// The package `powerconverters` (`import powerconverters;`): the MSL's
// Modelica.Electrical.PowerConverters, its subpackages nested packages of their own, each a
// file of powerconverters/ that this file imports, so that one import brings them all:
// `powerconverters.DCDC` (powerconverters/DCDC.spec, which imports its `Control`,
// powerconverters/DCDC/Control.spec), `powerconverters.DCAC`, `powerconverters.ACDC`. A spec
// names their components by the qualified names (`powerconverters.DCDC.ChopperStepDown`,
// `powerconverters.DCDC.Control.SignalPWM`), or by the short names where those are unique;
// each subpackage may also be imported alone (`import powerconverters.DCDC;`).
//
// As in the MSL, the converters are built of the ideal semiconductors of `electrical`; their
// firing signals are Boolean inputs (`discrete Boolean`), driven by a discrete equation
// (`chopper.fire_p = pwm.fire;`). The options the MSL takes by Boolean parameters
// (`useHeatPort`, `useConstantEnable`, `useConstantDutyCycle`) are structural constants; an
// input that a constant replaces is held at that constant and is left unconnected.

package powerconverters;

import "powerconverters/DCDC.spec";
import "powerconverters/DCAC.spec";
import "powerconverters/ACDC.spec";
