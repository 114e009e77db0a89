<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
<InverseDynamicsTool name="subject8_2d_gait10dof18musc_id">
<results_directory>id_gait10dof18musc</results_directory>
<model_file>subject8_2d_gait10dof18musc_scaled.osim</model_file>
<time_range>0 1.442962253</time_range>
<forces_to_exclude>Muscles Actuators</forces_to_exclude>
<external_loads_file>subject8_2d_gait10dof18musc_external_loads.xml</external_loads_file>
<coordinates_file>subject8_2d_gait10dof18musc_coordinates.mot</coordinates_file>
<lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>
<output_gen_force_file>subject8_2d_gait10dof18musc_inverse_dynamics.sto</output_gen_force_file>
</InverseDynamicsTool>
</OpenSimDocument>
