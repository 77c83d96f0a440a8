"""The aircraft: profiles, the JSBSim driver, trim, linearization, the linear plant, faults and the atmosphere."""
