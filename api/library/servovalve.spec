// The package `servovalve` (`import servovalve;`): the two-stage electro-hydraulic servovalve of
// Grossschmidt and Harf (2012) and the servo drive built on it. Its files are in servovalve/,
// each declaring `package servovalve;`; this file imports them all, so that one import brings
// the whole package.

package servovalve;

import "servovalve/torque_motor.spec";
import "servovalve/nozzle_flapper.spec";
import "servovalve/spool.spec";
import "servovalve/servovalve.spec";
import "servovalve/servo_drive.spec";
