# Runs the template planner with the example pose source: onestack run pipeline.yaml --plugin-path build
pipeline: template_demo
components:
  - {name: localization, component: example_pose_source}
  - {name: planner, component: my_planner, params: {speed: 3.0}}
