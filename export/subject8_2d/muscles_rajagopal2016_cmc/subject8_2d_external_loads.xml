<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
<ExternalLoads name="subject8_2d_loads">
<objects>
<ExternalForce name="ground_reaction"><applied_to_body>foot</applied_to_body><force_expressed_in_body>ground</force_expressed_in_body><point_expressed_in_body>ground</point_expressed_in_body><force_identifier>ground_force_v</force_identifier><point_identifier>ground_force_p</point_identifier><torque_identifier>ground_torque_</torque_identifier></ExternalForce>
<ExternalForce name="box_on_hands"><applied_to_body>forearm</applied_to_body><force_expressed_in_body>ground</force_expressed_in_body><point_expressed_in_body>ground</point_expressed_in_body><force_identifier>box_force_v</force_identifier><point_identifier>box_force_p</point_identifier><torque_identifier>box_torque_</torque_identifier></ExternalForce>
</objects>
<groups />
<datafile>subject8_2d_grf.mot</datafile>
</ExternalLoads>
</OpenSimDocument>
