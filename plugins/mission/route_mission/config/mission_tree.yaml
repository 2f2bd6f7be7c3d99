# Mission control's behaviour tree (docs/behavior_tree.md), ticked at every step of
# route_mission (5 Hz). The leaves are route_mission's (its README); a request is checked
# against the map when it arrives, and this tree takes an accepted mission from there.
root:
  fallback:
    - inverter: {condition: has_mission}       # nothing to do: idle
    - sequence:
        # Preparation: re-checked at every tick until all three hold, for at most 30 s.
        - timeout:
            seconds: 30
            child:
              retry:
                times: forever
                child:
                  sequence:
                    - condition: map_loaded
                    - condition: localization_ok
                    - condition: diagnostics_ok
        - action: plan_route                   # from the vehicle through the goals; fails: rejected
        - action: start_trip                   # mission/trip: the trip recorder's hook
        - action: drive                        # the route to the motion pipeline; running until arrived
        - action: stop_trip
    - action: report_failure                   # rejected (no route) or failed (not ready in time), with the reason
