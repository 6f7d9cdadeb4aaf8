import servovalve;

/// The servovalve of the standard library on its own (the package `servovalve`, the component
/// `servovalve.Servovalve`), for the analyses: the voltage `U` is its input, the spool position
/// `z` an output. `--component Servovalve` (or `load(..., "Servovalve")`) chooses the library's
/// component itself.
component Valve extends servovalve.Servovalve {
}
