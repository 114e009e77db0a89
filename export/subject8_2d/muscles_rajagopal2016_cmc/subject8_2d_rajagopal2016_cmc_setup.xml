<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
<CMCTool name="subject8_2d_rajagopal2016_cmc">
<model_file>subject8_2d_rajagopal2016_scaled_cmc.osim</model_file>
<replace_force_set>false</replace_force_set>
<force_set_files>subject8_2d_rajagopal2016_actuators.xml</force_set_files>
<results_directory>cmc</results_directory>
<initial_time>0</initial_time>
<final_time>1.442962253</final_time>
<solve_for_equilibrium_for_auxiliary_states>true</solve_for_equilibrium_for_auxiliary_states>
<maximum_number_of_integrator_steps>30000</maximum_number_of_integrator_steps>
<maximum_integrator_step_size>1</maximum_integrator_step_size>
<integrator_error_tolerance>1e-05</integrator_error_tolerance>
<external_loads_file>subject8_2d_rajagopal2016_external_loads.xml</external_loads_file>
<desired_kinematics_file>subject8_2d_rajagopal2016_coordinates.mot</desired_kinematics_file>
<task_set_file>subject8_2d_rajagopal2016_cmc_tasks.xml</task_set_file>
<constraints_file>subject8_2d_rajagopal2016_cmc_constraints.xml</constraints_file>
<lowpass_cutoff_frequency>-1</lowpass_cutoff_frequency>
<cmc_time_window>0.01</cmc_time_window>
<use_fast_optimization_target>true</use_fast_optimization_target>
<optimizer_algorithm>ipopt</optimizer_algorithm>
<use_verbose_printing>false</use_verbose_printing>
</CMCTool>
</OpenSimDocument>
