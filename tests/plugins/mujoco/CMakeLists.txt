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
