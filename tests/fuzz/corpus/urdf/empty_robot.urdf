<robot name="empty"/>
