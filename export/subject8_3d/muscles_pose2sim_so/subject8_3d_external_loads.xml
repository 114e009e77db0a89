<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
<ExternalLoads name="subject8_3d_loads">
<objects>
<ExternalForce name="ground_reaction_r"><applied_to_body>foot_r</applied_to_body><force_expressed_in_body>ground</force_expressed_in_body><point_expressed_in_body>ground</point_expressed_in_body><force_identifier>ground_force_r_v</force_identifier><point_identifier>ground_force_r_p</point_identifier><torque_identifier>ground_torque_r_</torque_identifier></ExternalForce>
<ExternalForce name="ground_reaction_l"><applied_to_body>foot_l</applied_to_body><force_expressed_in_body>ground</force_expressed_in_body><point_expressed_in_body>ground</point_expressed_in_body><force_identifier>ground_force_l_v</force_identifier><point_identifier>ground_force_l_p</point_identifier><torque_identifier>ground_torque_l_</torque_identifier></ExternalForce>
<ExternalForce name="box_on_hand_r"><applied_to_body>hand_r</applied_to_body><force_expressed_in_body>ground</force_expressed_in_body><point_expressed_in_body>ground</point_expressed_in_body><force_identifier>box_force_r_v</force_identifier><point_identifier>box_force_r_p</point_identifier><torque_identifier>box_torque_r_</torque_identifier></ExternalForce>
<ExternalForce name="box_on_hand_l"><applied_to_body>hand_l</applied_to_body><force_expressed_in_body>ground</force_expressed_in_body><point_expressed_in_body>ground</point_expressed_in_body><force_identifier>box_force_l_v</force_identifier><point_identifier>box_force_l_p</point_identifier><torque_identifier>box_torque_l_</torque_identifier></ExternalForce>
</objects>
<groups />
<datafile>subject8_3d_grf.mot</datafile>
</ExternalLoads>
</OpenSimDocument>
