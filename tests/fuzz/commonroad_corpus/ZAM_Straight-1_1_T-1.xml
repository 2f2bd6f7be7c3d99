<?xml version="1.0" encoding="UTF-8"?>
<!-- Written for onestack's tests: a straight two-lane road (one direction), a parked car in the
     right lane, a car replayed along its recorded trajectory in the left lane, a speed sign
     (DEU 274, 13.9 m/s), a traffic light at the end of the first section, and a planning
     problem whose goal is a rectangle 150 m ahead, reached between 10 s and 30 s at 0..14 m/s. -->
<commonRoad timeStepSize="0.1" commonRoadVersion="2020a" author="onestack" affiliation="onestack" source="hand-written" benchmarkID="ZAM_Straight-1_1_T-1" date="2026-12-15">
  <location><geoNameId>-999</geoNameId><gpsLatitude>999</gpsLatitude><gpsLongitude>999</gpsLongitude></location>
  <scenarioTags><Urban/></scenarioTags>
  <lanelet id="10">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point><point><x>100</x><y>3.5</y></point><lineMarking>dashed</lineMarking></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>50</x><y>0</y></point><point><x>100</x><y>0</y></point><lineMarking>solid</lineMarking></rightBound>
    <successor ref="20"/>
    <adjacentLeft ref="11" drivingDir="same"/>
    <stopLine><lineMarking>solid</lineMarking><trafficLightRef ref="300"/></stopLine>
    <laneletType>urban</laneletType>
    <trafficSignRef ref="200"/>
  </lanelet>
  <lanelet id="11">
    <leftBound><point><x>0</x><y>7</y></point><point><x>100</x><y>7</y></point><lineMarking>solid</lineMarking></leftBound>
    <rightBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point><point><x>100</x><y>3.5</y></point><lineMarking>dashed</lineMarking></rightBound>
    <successor ref="21"/>
    <adjacentRight ref="10" drivingDir="same"/>
    <laneletType>urban</laneletType>
    <trafficSignRef ref="200"/>
  </lanelet>
  <lanelet id="20">
    <leftBound><point><x>100</x><y>3.5</y></point><point><x>250</x><y>3.5</y></point><lineMarking>dashed</lineMarking></leftBound>
    <rightBound><point><x>100</x><y>0</y></point><point><x>250</x><y>0</y></point><lineMarking>solid</lineMarking></rightBound>
    <adjacentLeft ref="21" drivingDir="same"/>
    <laneletType>urban</laneletType>
    <trafficSignRef ref="200"/>
  </lanelet>
  <lanelet id="21">
    <leftBound><point><x>100</x><y>7</y></point><point><x>250</x><y>7</y></point><lineMarking>solid</lineMarking></leftBound>
    <rightBound><point><x>100</x><y>3.5</y></point><point><x>250</x><y>3.5</y></point><lineMarking>dashed</lineMarking></rightBound>
    <adjacentRight ref="20" drivingDir="same"/>
    <laneletType>urban</laneletType>
    <trafficSignRef ref="200"/>
  </lanelet>
  <trafficSign id="200">
    <trafficSignElement><trafficSignID>274</trafficSignID><additionalValue>13.89</additionalValue></trafficSignElement>
  </trafficSign>
  <trafficSign id="201">
    <trafficSignElement><trafficSignID>206</trafficSignID></trafficSignElement>
  </trafficSign>
  <trafficLight id="300">
    <cycle>
      <cycleElement><duration>60</duration><color>red</color></cycleElement>
      <cycleElement><duration>600</duration><color>green</color></cycleElement>
    </cycle>
  </trafficLight>
  <intersection id="400"><incoming id="401"><incomingLanelet ref="10"/></incoming></intersection>
  <staticObstacle id="500">
    <type>parkedVehicle</type>
    <shape><rectangle><length>4.5</length><width>1.8</width></rectangle></shape>
    <initialState><position><point><x>180</x><y>1.75</y></point></position><orientation><exact>0</exact></orientation><time><exact>0</exact></time></initialState>
  </staticObstacle>
  <dynamicObstacle id="600">
    <type>car</type>
    <shape><rectangle><length>4.5</length><width>1.8</width></rectangle></shape>
    <initialState><position><point><x>30</x><y>5.25</y></point></position><orientation><exact>0</exact></orientation><time><exact>0</exact></time><velocity><exact>10</exact></velocity></initialState>
    <trajectory>
      <state><position><point><x>80</x><y>5.25</y></point></position><orientation><exact>0</exact></orientation><time><exact>50</exact></time><velocity><exact>10</exact></velocity></state>
      <state><position><point><x>130</x><y>5.25</y></point></position><orientation><exact>0</exact></orientation><time><exact>100</exact></time><velocity><exact>10</exact></velocity></state>
      <state><position><point><x>230</x><y>5.25</y></point></position><orientation><exact>0</exact></orientation><time><exact>200</exact></time><velocity><exact>10</exact></velocity></state>
    </trajectory>
  </dynamicObstacle>
  <environmentObstacle id="700">
    <type>building</type>
    <shape><rectangle><length>20</length><width>10</width><center><x>60</x><y>-12</y></center></rectangle></shape>
  </environmentObstacle>
  <planningProblem id="900">
    <initialState>
      <position><point><x>10</x><y>1.75</y></point></position>
      <velocity><exact>0</exact></velocity>
      <orientation><exact>0</exact></orientation>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
      <time><exact>0</exact></time>
    </initialState>
    <goalState>
      <position><rectangle><length>10</length><width>3.5</width><orientation>0</orientation><center><x>150</x><y>1.75</y></center></rectangle></position>
      <time><intervalStart>100</intervalStart><intervalEnd>300</intervalEnd></time>
      <velocity><intervalStart>0</intervalStart><intervalEnd>14</intervalEnd></velocity>
      <orientation><intervalStart>-0.5</intervalStart><intervalEnd>0.5</intervalEnd></orientation>
    </goalState>
  </planningProblem>
</commonRoad>
