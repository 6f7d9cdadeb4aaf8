// The package `hydraulics` (`import hydraulics;`): its files are in hydraulics/, each declaring
// `package hydraulics;`, and this file imports them all, so that one import brings the whole
// package. The servovalve's own elements (Resistor, Nozzle, Tee, Cap, Oil) connect by equal
// poles, as in the paper; the circuit elements by summing flows.

package hydraulics;

import "hydraulics/oil.spec";
import "hydraulics/resistor.spec";
import "hydraulics/nozzle.spec";
import "hydraulics/tee.spec";
import "hydraulics/circuit.spec";
import "hydraulics/datasheet.spec";
