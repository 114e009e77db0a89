<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
<AnalyzeTool name="subject8_2d_rajagopal2016_cmc_jr">
<model_file>subject8_2d_rajagopal2016_scaled_cmc.osim</model_file>
<force_set_files>subject8_2d_rajagopal2016_actuators.xml</force_set_files><replace_force_set>false</replace_force_set>
<results_directory>jr_cmc</results_directory>
<initial_time>0</initial_time>
<final_time>1.43296225</final_time>
<solve_for_equilibrium_for_auxiliary_states>true</solve_for_equilibrium_for_auxiliary_states>
<AnalysisSet name="Analyses"><objects>
<JointReaction name="JointReaction"><on>true</on><start_time>0</start_time><end_time>1.43296225</end_time><step_interval>1</step_interval><in_degrees>true</in_degrees><forces_file>cmc/subject8_2d_rajagopal2016_cmc_Actuation_force.sto</forces_file><joint_names>back</joint_names><apply_on_bodies>child</apply_on_bodies><express_in_frame>pelvis</express_in_frame></JointReaction>
</objects></AnalysisSet>
<ControllerSet name="Controllers"><objects /></ControllerSet>
<external_loads_file>subject8_2d_rajagopal2016_external_loads.xml</external_loads_file>
<coordinates_file>cmc/subject8_2d_rajagopal2016_cmc_Kinematics_q.sto</coordinates_file>
<lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>
</AnalyzeTool>
</OpenSimDocument>
