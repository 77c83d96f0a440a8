"""nfc: neuro-flight-control research on JSBSim."""
