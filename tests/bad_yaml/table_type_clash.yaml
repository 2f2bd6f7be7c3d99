# expect: 3:5 topic 'localization/pose' carries onestack.examples.Counter, but the topic table fixes it to onestack.msgs.Pose
components:
  - name: fake_pose
    component: example_counter
    remap: {out: localization/pose}
