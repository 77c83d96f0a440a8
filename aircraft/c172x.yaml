# Aircraft profile of the Cessna 172 (c172x) shipped with the jsbsim wheel.
# Its flight control system is mechanical: normalised stick and pedal commands
# map onto deflections (JSBSim aerosurface_scale), so the profile converts deg
# to those commands. See nfc/profile.py for the format.
name: c172x
description: Cessna 172 of the JSBSim distribution (stock c172x)
model: c172x
aircraft_dir: jsbsim
surfaces:
  # -1..+1 -> -28..+23 deg, actuator clipped at +-0.34 rad (19.48 deg)
  elevator: {command: fcs/elevator-cmd-norm, command_unit: norm, norm_deg: [-28, 23],
             position: fcs/elevator-pos-rad, position_unit: rad, limits_deg: [-19.48, 19.48]}
  # left -20..+15 deg, right mirrored: the effective aileron 0.5 (left - right) is +-17.5 deg
  aileron:  {command: fcs/aileron-cmd-norm, command_unit: norm, norm_deg: [-17.5, 17.5],
             position: fcs/effective-aileron-pos, position_unit: rad, limits_deg: [-17.5, 17.5],
             rate_limit_dps: 89.95}
  rudder:   {command: fcs/rudder-cmd-norm, command_unit: norm, norm_deg: [-16, 16],
             position: fcs/rudder-pos-rad, position_unit: rad, limits_deg: [-16, 16]}
throttle: fcs/throttle-cmd-norm
set:
  fcs/mixture-cmd-norm: 1
  propulsion/magneto_cmd: 3
  propulsion/set-running: -1
engine_steady_state: true
envelope:            # range of the c172x aerodynamic tables
  alpha_deg: [-5, 25]
  beta_deg: [-20, 20]
fault_hooks:
  stuck: fcs/{surface}-actuator/malfunction/fail_stuck
