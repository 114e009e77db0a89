<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
<AnalyzeTool name="subject8_3d_pose2sim_so_jr">
<model_file>subject8_3d_pose2sim_scaled.osim</model_file>
<force_set_files>subject8_3d_pose2sim_actuators.xml</force_set_files><replace_force_set>false</replace_force_set>
<results_directory>jr_so</results_directory>
<initial_time>0</initial_time>
<final_time>2.138937099</final_time>
<solve_for_equilibrium_for_auxiliary_states>true</solve_for_equilibrium_for_auxiliary_states>
<AnalysisSet name="Analyses"><objects>
<JointReaction name="JointReaction"><on>true</on><start_time>0</start_time><end_time>2.138937099</end_time><step_interval>4</step_interval><in_degrees>true</in_degrees><forces_file>so/subject8_3d_pose2sim_so_StaticOptimization_force.sto</forces_file><joint_names>L5_S1_IVDjnt</joint_names><apply_on_bodies>child</apply_on_bodies><express_in_frame>sacrum</express_in_frame></JointReaction>
</objects></AnalysisSet>
<ControllerSet name="Controllers"><objects /></ControllerSet>
<external_loads_file>subject8_3d_pose2sim_external_loads.xml</external_loads_file>
<coordinates_file>subject8_3d_pose2sim_coordinates.mot</coordinates_file>
<lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>
</AnalyzeTool>
</OpenSimDocument>
