<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
<AnalyzeTool name="subject8_2d_so">
<model_file>subject8_2d.osim</model_file>
<replace_force_set>false</replace_force_set>
<results_directory>so_results</results_directory>
<initial_time>0</initial_time>
<final_time>1.442962253</final_time>
<solve_for_equilibrium_for_auxiliary_states>true</solve_for_equilibrium_for_auxiliary_states>
<AnalysisSet name="Analyses"><objects>
<StaticOptimization name="StaticOptimization">
<on>true</on><start_time>0</start_time><end_time>1.442962253</end_time><step_interval>1</step_interval>
<in_degrees>true</in_degrees><use_model_force_set>true</use_model_force_set>
<activation_exponent>2</activation_exponent><use_muscle_physiology>true</use_muscle_physiology>
<optimizer_convergence_criterion>0.0001</optimizer_convergence_criterion>
<optimizer_max_iterations>100</optimizer_max_iterations>
</StaticOptimization>
</objects></AnalysisSet>
<ControllerSet name="Controllers"><objects /></ControllerSet>
<external_loads_file>subject8_2d_external_loads.xml</external_loads_file>
<coordinates_file>subject8_2d_coordinates.mot</coordinates_file>
<lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>
</AnalyzeTool>
</OpenSimDocument>
