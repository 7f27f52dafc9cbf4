pois_add_test(NAME mujoco_tasks_test SOURCES models_test.cpp tasks_test.cpp LINK pois_mujoco_components)
pois_mujoco_copy_models(mujoco_tasks_test "$<TARGET_FILE_DIR:mujoco_tasks_test>")

# Own executable: it replaces malloc to count allocations made by step().
pois_add_test(NAME mujoco_allocation_test SOURCES allocation_test.cpp
  LINK pois_mujoco_components pois_test_allocation_counter)
pois_mujoco_copy_models(mujoco_allocation_test "$<TARGET_FILE_DIR:mujoco_allocation_test>")

# Loads the built plugin library as the host does.
pois_add_test(NAME mujoco_plugin_test SOURCES plugin_load_test.cpp LINK pois_framework)
add_dependencies(mujoco_plugin_test pois-plugin-mujoco)
target_compile_definitions(mujoco_plugin_test PRIVATE POIS_MUJOCO_PLUGIN_FILE="$<TARGET_FILE:pois-plugin-mujoco>")

# Prints the figures docs/environments.md quotes (random-policy returns; one linear
# controller on the MuJoCo and Box2D double pendulums). Not a test.
add_executable(mujoco_reference_returns reference_returns.cpp)
target_link_libraries(mujoco_reference_returns PRIVATE pois_mujoco_components pois_box2d_components pois_warnings)
pois_mujoco_copy_models(mujoco_reference_returns "$<TARGET_FILE_DIR:mujoco_reference_returns>")

# Through the app: a broken MJCF file is a manifest error at the `model` key.
pois_add_test(NAME mujoco_manifest_test SOURCES manifest_error_test.cpp)
add_dependencies(mujoco_manifest_test pois pois-plugin-mujoco pois-plugin-gaussian pois-plugin-linesearch)
target_compile_definitions(mujoco_manifest_test PRIVATE POIS_EXECUTABLE="$<TARGET_FILE:pois>")
